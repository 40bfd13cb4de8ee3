"""Exact Riemann solver for the 1D Euler equations of an ideal gas (Toro 2009, ch. 4).

    rho, u, p = solve(rhoL, uL, pL, rhoR, uR, pR, gamma, x, t, x0)
    rho, u, p = sod_periodic(x, t)          # the sod_1d scene (periodic box [0, 2])
    pstar, ustar = star_state(rhoL, uL, pL, rhoR, uR, pR, gamma)

Run `/usr/bin/python3 exact_riemann.py` to check the solver against Toro's tables.
"""

import math

import numpy as np

__all__ = ["star_state", "solve", "sod_periodic", "SOD_LEFT", "SOD_RIGHT", "SOD_GAMMA"]

# sod_1d scene: (rho, u, P) on [0, 1) and [1, 2) of the periodic box [0, 2].
SOD_LEFT = (1.0, 0.0, 1.0)
SOD_RIGHT = (0.125, 0.0, 0.1)
SOD_GAMMA = 1.4


def _pressure_function(p, rhoK, pK, cK, g):
    """Toro's f_K(p) and its derivative (Eq. 4.6/4.7, 4.37)."""
    if p > pK:  # shock
        A = 2.0 / ((g + 1.0) * rhoK)
        B = (g - 1.0) / (g + 1.0) * pK
        q = math.sqrt(A / (p + B))
        return (p - pK) * q, q * (1.0 - 0.5 * (p - pK) / (B + p))
    # rarefaction
    r = p / pK
    f = 2.0 * cK / (g - 1.0) * (r ** ((g - 1.0) / (2.0 * g)) - 1.0)
    df = 1.0 / (rhoK * cK) * r ** (-(g + 1.0) / (2.0 * g))
    return f, df


def _guess_pressure(rhoL, uL, pL, cL, rhoR, uR, pR, cR, g):
    """Toro's adaptive initial guess (section 9.5.1: PVRS, TRRS or TSRS)."""
    quser = 2.0
    cup = 0.25 * (rhoL + rhoR) * (cL + cR)
    ppv = max(0.0, 0.5 * (pL + pR) + 0.5 * (uL - uR) * cup)
    pmin, pmax = min(pL, pR), max(pL, pR)
    if pmax / pmin <= quser and pmin <= ppv <= pmax:
        return ppv
    if ppv < pmin:  # two-rarefaction
        z = (g - 1.0) / (2.0 * g)
        pq = (pL / pR) ** z
        um = (pq * uL / cL + uR / cR + 2.0 / (g - 1.0) * (pq - 1.0)) / (pq / cL + 1.0 / cR)
        ptl = 1.0 + 0.5 * (g - 1.0) / cL * (uL - um)
        ptr = 1.0 + 0.5 * (g - 1.0) / cR * (um - uR)
        return 0.5 * (pL * ptl ** (1.0 / z) + pR * ptr ** (1.0 / z))
    # two-shock
    gL = math.sqrt((2.0 / ((g + 1.0) * rhoL)) / ((g - 1.0) / (g + 1.0) * pL + ppv))
    gR = math.sqrt((2.0 / ((g + 1.0) * rhoR)) / ((g - 1.0) / (g + 1.0) * pR + ppv))
    return (gL * pL + gR * pR - (uR - uL)) / (gL + gR)


def star_state(rhoL, uL, pL, rhoR, uR, pR, gamma, tol=1e-14, max_iter=200):
    """Pressure and velocity of the star region (Newton iteration on f(p) = 0, Toro 4.5)."""
    g = float(gamma)
    if min(rhoL, rhoR, pL, pR) <= 0:
        raise ValueError("densities and pressures must be positive")
    cL = math.sqrt(g * pL / rhoL)
    cR = math.sqrt(g * pR / rhoR)
    du = uR - uL
    if 2.0 / (g - 1.0) * (cL + cR) <= du:
        raise ValueError("the initial states generate vacuum (pressure positivity violated)")
    p = max(_guess_pressure(rhoL, uL, pL, cL, rhoR, uR, pR, cR, g), 1e-14 * min(pL, pR))
    for _ in range(max_iter):
        fL, dfL = _pressure_function(p, rhoL, pL, cL, g)
        fR, dfR = _pressure_function(p, rhoR, pR, cR, g)
        p_new = p - (fL + fR + du) / (dfL + dfR)
        if p_new <= 0.0:
            p_new = 0.5 * p  # stay positive (Toro uses a small tolerance instead)
        change = 2.0 * abs(p_new - p) / (p_new + p)
        p = p_new
        if change < tol:
            break
    else:
        raise RuntimeError("exact Riemann solver: Newton iteration did not converge")
    fL, _ = _pressure_function(p, rhoL, pL, cL, g)
    fR, _ = _pressure_function(p, rhoR, pR, cR, g)
    return p, 0.5 * (uL + uR) + 0.5 * (fR - fL)


def solve(rhoL, uL, pL, rhoR, uR, pR, gamma, x, t, x0=0.0):
    """Exact solution at positions x and time t of the Riemann problem centred at x0.

    Returns numpy arrays (rho, u, p) shaped like x. At t <= 0 the initial states
    (left for x < x0, right for x >= x0).
    """
    g = float(gamma)
    x = np.asarray(x, dtype=float)
    rho = np.empty_like(x)
    u = np.empty_like(x)
    p = np.empty_like(x)
    if t <= 0:
        left = x < x0
        rho[...] = np.where(left, rhoL, rhoR)
        u[...] = np.where(left, uL, uR)
        p[...] = np.where(left, pL, pR)
        return rho, u, p

    ps, us = star_state(rhoL, uL, pL, rhoR, uR, pR, g)
    cL = math.sqrt(g * pL / rhoL)
    cR = math.sqrt(g * pR / rhoR)
    G1 = (g - 1.0) / (2.0 * g)
    G2 = (g + 1.0) / (2.0 * g)
    G4 = 2.0 / (g - 1.0)
    G5 = 2.0 / (g + 1.0)
    G6 = (g - 1.0) / (g + 1.0)
    S = (x - x0) / t

    def assign(mask, r, v, q):
        rho[mask] = r if np.isscalar(r) else r[mask]
        u[mask] = v if np.isscalar(v) else v[mask]
        p[mask] = q if np.isscalar(q) else q[mask]

    left = S <= us
    # --- left of the contact
    if ps > pL:  # left shock
        SL = uL - cL * math.sqrt(G2 * ps / pL + G1)
        rs = rhoL * (ps / pL + G6) / (G6 * ps / pL + 1.0)
        assign(left & (S <= SL), rhoL, uL, pL)
        assign(left & (S > SL), rs, us, ps)
    else:  # left rarefaction
        SHL = uL - cL
        STL = us - cL * (ps / pL) ** G1
        assign(left & (S <= SHL), rhoL, uL, pL)
        assign(left & (S > STL), rhoL * (ps / pL) ** (1.0 / g), us, ps)
        fan = left & (S > SHL) & (S <= STL)
        base = G5 + G6 / cL * (uL - S)
        assign(fan, rhoL * np.abs(base) ** G4, G5 * (cL + 0.5 * (g - 1.0) * uL + S),
               pL * np.abs(base) ** (G4 * g))
    # --- right of the contact
    right = ~left
    if ps > pR:  # right shock
        SR = uR + cR * math.sqrt(G2 * ps / pR + G1)
        rs = rhoR * (ps / pR + G6) / (G6 * ps / pR + 1.0)
        assign(right & (S >= SR), rhoR, uR, pR)
        assign(right & (S < SR), rs, us, ps)
    else:  # right rarefaction
        SHR = uR + cR
        STR = us + cR * (ps / pR) ** G1
        assign(right & (S >= SHR), rhoR, uR, pR)
        assign(right & (S <= STR), rhoR * (ps / pR) ** (1.0 / g), us, ps)
        fan = right & (S < SHR) & (S > STR)
        base = G5 - G6 / cR * (uR - S)
        assign(fan, rhoR * np.abs(base) ** G4, G5 * (-cR + 0.5 * (g - 1.0) * uR + S),
               pR * np.abs(base) ** (G4 * g))
    return rho, u, p


def sod_periodic(x, t, left=SOD_LEFT, right=SOD_RIGHT, gamma=SOD_GAMMA, box=2.0):
    """Exact solution of the sod_1d scene: periodic box [0, box), `left` (rho, u, P) on
    [0, box/2), `right` on [box/2, box).

    Two Riemann problems: at x = box/2 (left | right) and at x = 0 == box (right | left).
    Each x belongs to the nearer discontinuity's fan; exact while the waves have not
    interacted (t = 0.2 for the default states). Returns (rho, u, p) shaped like x.
    """
    x = np.mod(np.asarray(x, dtype=float), box)
    half = 0.5 * box
    rho = np.empty_like(x)
    u = np.empty_like(x)
    p = np.empty_like(x)
    centre = np.abs(x - half) <= 0.25 * box  # nearer the discontinuity at box/2
    r, v, q = solve(*left, *right, gamma, x[centre], t, half)
    rho[centre], u[centre], p[centre] = r, v, q
    edge = ~centre
    xe = np.where(x[edge] > half, x[edge] - box, x[edge])  # boundary at 0, in (-box/4, box/4)
    r, v, q = solve(*right, *left, gamma, xe, t, 0.0)
    rho[edge], u[edge], p[edge] = r, v, q
    return rho, u, p


def _self_test():
    # Toro (2009) table 4.2: p*, u*, and (table 4.3) rho*L, rho*R.
    cases = [
        ((1.0, 0.0, 1.0, 0.125, 0.0, 0.1), (0.30313, 0.92745)),
        ((1.0, -2.0, 0.4, 1.0, 2.0, 0.4), (0.00189, 0.00000)),
        ((1.0, 0.0, 1000.0, 1.0, 0.0, 0.01), (460.894, 19.5975)),
        ((1.0, 0.0, 0.01, 1.0, 0.0, 100.0), (46.0950, -6.19633)),
        ((5.99924, 19.5975, 460.894, 5.99242, -6.19633, 46.0950), (1691.64, 8.68975)),
    ]
    for states, (p_ref, u_ref) in cases:
        ps, us = star_state(*states, 1.4)
        assert abs(ps - p_ref) <= 1e-4 * max(1.0, abs(p_ref)) + 1e-5, (states, ps, p_ref)
        assert abs(us - u_ref) <= 1e-4 * max(1.0, abs(u_ref)) + 1e-5, (states, us, u_ref)
    x = np.linspace(0.0, 1.0, 1001)
    rho, u, p = solve(1.0, 0.0, 1.0, 0.125, 0.0, 0.1, 1.4, x, 0.25, 0.5)
    assert abs(rho[np.searchsorted(x, 0.6)] - 0.42632) < 1e-4  # left star state
    assert abs(rho[np.searchsorted(x, 0.8)] - 0.26557) < 1e-4  # right star state
    assert rho[0] == 1.0 and rho[-1] == 0.125
    # sod_periodic: symmetric about x = 1 +- the mirror; mass conserved.
    xs = (np.arange(20000) + 0.5) * 2.0 / 20000
    r2, u2, p2 = sod_periodic(xs, 0.2)
    assert abs(np.mean(r2) * 2.0 - (1.0 + 0.125)) < 1e-3
    # The periodic setup is mirror-symmetric about x = 1.5 (and 0.5): rho even, u odd.
    rm, um, _ = sod_periodic(3.0 - xs, 0.2)
    assert np.allclose(rm, r2, atol=1e-12) and np.allclose(um, -u2, atol=1e-12)
    r_a, _, _ = solve(*SOD_LEFT, *SOD_RIGHT, 1.4, xs[(xs > 0.5) & (xs < 1.5)], 0.2, 1.0)
    assert np.array_equal(r_a, r2[(xs > 0.5) & (xs < 1.5)])
    print("exact_riemann: self-test passed")


if __name__ == "__main__":
    _self_test()
