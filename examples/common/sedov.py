"""Exact Sedov-Taylor point-blast solution (uniform medium, strong shock, P0 -> 0).

    R = shock_radius(t, E, rho0, gamma, nu)           # R = (E t^2 / (alpha rho0))^(1/(nu+2))
    rho, v_r, P = profile(r, t, E, rho0, gamma, nu)   # arrays on the radii r
    a = alpha(gamma, nu); x0 = xi0(gamma, nu)         # R = xi0 (E t^2 / rho0)^(1/(nu+2))
    sol = solution(gamma, nu)                         # the tabulated similarity functions

nu = 1 (planar; E per unit area, the blast spreading to both sides of the plane),
nu = 2 (cylindrical; E per unit length), nu = 3 (spherical).

Method (Sedov 1959; Landau & Lifshitz, Fluid Mechanics §106; Book 1991, NRL "Standard test
problems"; Kamm & Timmes 2007, LA-UR-07-2849). With R(t) = A t^delta, delta = 2/(nu+2),
lambda = r/R and
    v = Rdot U(lambda),  rho = rho0 G(lambda),  p = rho0 Rdot^2 P(lambda),
mass, momentum and entropy conservation become the ODEs (a = (delta-1)/delta, w = U - lambda)
    w G' + G U' + (nu-1) G U / lambda = 0
    a U + w U' + P'/G = 0
    2a + w P'/P - gamma w G'/G = 0,
solved here for U', G', P':
    U' = [-a U w + c2 (2a/gamma + (nu-1) U/lambda)] / (w^2 - c2),   c2 = gamma P/G
    G'/G = -(U' + (nu-1) U/lambda)/w,     P'/P = -2a/w - gamma (U' + (nu-1) U/lambda)/w.
They are integrated with a fixed-step RK4 in s = ln(lambda) from the strong-shock
(Rankine-Hugoniot) state at lambda = 1,
    U = 2/(gamma+1),  G = (gamma+1)/(gamma-1),  P = 2/(gamma+1),
in to lambda = 1e-7 (U, ln G, ln P and the energy integral are the RK4 state). The energy
    E = sigma_nu rho0 Rdot^2 R^nu int_0^1 (G U^2/2 + P/(gamma-1)) lambda^(nu-1) dlambda,
sigma_nu = 2, 2 pi, 4 pi, gives alpha = sigma_nu delta^2 J (E = alpha rho0 R^(nu+2)/t^2).
The mass integral int_0^1 G lambda^(nu-1) dlambda = 1/nu (all swept-up mass lies inside
the shock) is a built-in accuracy check.

Run `/usr/bin/python3 sedov.py` for the self-test (alpha, xi0 against the literature).
"""

import math

import numpy as np

__all__ = ["solution", "alpha", "xi0", "shock_radius", "profile"]

_SIGMA = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}
_CACHE = {}


def _rhs(s, y, gamma, nu, a):
    """d/ds of (U, ln G, ln P, J) with s = ln(lambda)."""
    lam = math.exp(s)
    U, lnG, lnP = y[0], y[1], y[2]
    G, P = math.exp(lnG), math.exp(lnP)
    w = U - lam
    c2 = gamma * P / G
    geo = (nu - 1) * U / lam
    dU = (-a * U * w + c2 * (2.0 * a / gamma + geo)) / (w * w - c2)
    dlnG = -(dU + geo) / w
    dlnP = -2.0 * a / w - gamma * (dU + geo) / w
    ln = lam**nu  # lambda^(nu-1) dlambda = lambda^nu ds
    return (lam * dU, lam * dlnG, lam * dlnP, (0.5 * G * U * U + P / (gamma - 1.0)) * ln, G * ln)


def _integrate(gamma, nu, n_steps, lam_min):
    delta = 2.0 / (nu + 2.0)
    a = (delta - 1.0) / delta
    g1 = gamma + 1.0
    y = [2.0 / g1, math.log(g1 / (gamma - 1.0)), math.log(2.0 / g1), 0.0, 0.0]
    s_end = math.log(lam_min)
    h = s_end / n_steps  # negative: from lambda = 1 inward
    out = np.empty((n_steps + 1, 6))
    s = 0.0
    out[0] = (s, *y)
    for i in range(n_steps):
        k1 = _rhs(s, y, gamma, nu, a)
        y2 = [y[j] + 0.5 * h * k1[j] for j in range(5)]
        k2 = _rhs(s + 0.5 * h, y2, gamma, nu, a)
        y3 = [y[j] + 0.5 * h * k2[j] for j in range(5)]
        k3 = _rhs(s + 0.5 * h, y3, gamma, nu, a)
        y4 = [y[j] + h * k3[j] for j in range(5)]
        k4 = _rhs(s + h, y4, gamma, nu, a)
        y = [y[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) for j in range(5)]
        s = (i + 1) * h
        out[i + 1] = (s, *y)
    return out


def solution(gamma, nu, n_steps=4000, lam_min=1e-7):
    """The similarity solution as a dict (cached per gamma, nu):

    lam (increasing, lam_min..1), U, G, P (v = Rdot U, rho = rho0 G, p = rho0 Rdot^2 P),
    J (energy integral), alpha, xi0 = alpha^(-1/(nu+2)), mass (int G lam^(nu-1), = 1/nu),
    lam_core (inside it the central asymptotics are used).

    Inward integration of U is unstable near the centre (a deviation from the regular
    solution U = lam/gamma grows like lam^-(nu-1)), so the ODE solution is kept only down
    to lam_core, where |gamma U/lam - 1| is smallest (below lam = 0.5), and continued inside
    by the centre's asymptotics U = lam/gamma, P = P_core, G = G_core (lam/lam_core)^(nu/(gamma-1)).
    """
    nu = int(nu)
    if nu not in _SIGMA:
        raise ValueError(f"nu = {nu}: must be 1 (planar), 2 (cylindrical) or 3 (spherical)")
    gamma = float(gamma)
    if not gamma > 1.0:
        raise ValueError(f"gamma = {gamma}: must be > 1")
    key = (gamma, nu, n_steps, lam_min)
    if key in _CACHE:
        return _CACHE[key]
    tab = _integrate(gamma, nu, n_steps, lam_min)
    with np.errstate(over="ignore", invalid="ignore"):
        lam_all = np.exp(tab[:, 0])
        dev = np.abs(gamma * tab[:, 1] / lam_all - 1.0)
    dev = np.where(np.isfinite(dev) & (lam_all <= 0.5), dev, np.inf)
    ic = int(np.argmin(dev))
    lam_c = lam_all[ic]
    U_c, G_c, P_c = tab[ic, 1], math.exp(tab[ic, 2]), math.exp(tab[ic, 3])
    k = nu / (gamma - 1.0)
    # integrals from s = 0 down to s_cut are -y there; add the core's analytically
    J = -tab[ic, 4] + P_c / (gamma - 1.0) * lam_c**nu / nu \
        + 0.5 * G_c * (lam_c / gamma) ** 2 * lam_c**nu / (nu + k + 2.0)
    mass = -tab[ic, 5] + G_c * lam_c**nu / (nu + k)
    outer = tab[: ic + 1][::-1]  # increasing lambda, lam_c..1
    n_core = max(2, int(np.ceil(math.log(lam_c / lam_min) / 0.05)))
    lam_core = np.exp(np.linspace(math.log(lam_min), math.log(lam_c), n_core))[:-1]
    lam = np.concatenate([lam_core, np.exp(outer[:, 0])])
    U = np.concatenate([lam_core * (U_c / lam_c), outer[:, 1]])
    G = np.concatenate([G_c * (lam_core / lam_c) ** k, np.exp(outer[:, 2])])
    P = np.concatenate([np.full(lam_core.shape, P_c), np.exp(outer[:, 3])])
    lam[-1] = 1.0
    delta = 2.0 / (nu + 2.0)
    alph = _SIGMA[nu] * delta**2 * J
    sol = {"gamma": gamma, "nu": nu, "lam": lam, "U": U, "G": G, "P": P, "J": J,
           "alpha": alph, "xi0": alph ** (-1.0 / (nu + 2.0)), "mass": mass,
           "lam_core": lam_c, "core_dev": float(dev[ic])}
    _CACHE[key] = sol
    return sol


def alpha(gamma, nu):
    """E = alpha rho0 R^(nu+2) / t^2."""
    return solution(gamma, nu)["alpha"]


def xi0(gamma, nu):
    """R = xi0 (E t^2 / rho0)^(1/(nu+2))."""
    return solution(gamma, nu)["xi0"]


def shock_radius(t, E, rho0, gamma, nu):
    """R_shock(t) = (E t^2 / (alpha rho0))^(1/(nu+2)) (t may be an array)."""
    t = np.asarray(t, dtype=float)
    R = (E * t**2 / (alpha(gamma, nu) * rho0)) ** (1.0 / (nu + 2.0))
    return R if R.ndim else float(R)


def profile(r, t, E, rho0, gamma, nu, P0=0.0):
    """rho, v_r, P at the radii r (any shape) at time t > 0.

    Outside the shock: rho0, 0, P0 (P0 = 0 is the similarity solution's ambient pressure;
    give the real one for plotting). Inside, P0 is not added (strong-shock limit).
    """
    r = np.abs(np.asarray(r, dtype=float))
    sol = solution(gamma, nu)
    R = shock_radius(t, E, rho0, gamma, nu)
    Rdot = 2.0 / (nu + 2.0) * R / t
    lam = r / R
    inside = lam <= 1.0
    lc = np.clip(lam, sol["lam"][0], 1.0)
    # interpolate in ln(lambda); log G, log P are smooth there (G ~ lam^k near the centre)
    x = np.log(sol["lam"])
    xl = np.log(lc)
    G = np.exp(np.interp(xl, x, np.log(sol["G"])))
    U = np.interp(xl, x, sol["U"])
    P = np.exp(np.interp(xl, x, np.log(sol["P"])))
    small = lam < sol["lam"][0]  # deeper than the table: U = lam/gamma, G ~ lam^(nu/(gamma-1))
    if np.any(small):
        lr = lam / sol["lam"][0]
        U = np.where(small, sol["U"][0] * lr, U)
        G = np.where(small, sol["G"][0] * lr ** (nu / (gamma - 1.0)), G)
    rho = np.where(inside, rho0 * G, rho0)
    v = np.where(inside, Rdot * U, 0.0)
    p = np.where(inside, rho0 * Rdot**2 * P, P0)
    return rho, v, p


def _self_test():
    # Literature values (alpha with E = alpha rho0 R^(nu+2)/t^2, xi0 = alpha^(-1/(nu+2))):
    #   spherical, gamma = 1.4: xi0 = 1.033 (Landau & Lifshitz §106, Sedov 1959), alpha = 0.851
    #     (Kamm & Timmes 2007: 0.8511, their standard test E = 0.851072 puts R = 1 at t = 1);
    #   spherical, gamma = 5/3: xi0 = 1.152 (1.15167, the usual SPH Sedov tests), alpha 0.4936;
    #   cylindrical, gamma = 1.4: alpha = 0.9840 (Kamm & Timmes; E = 0.311357 -> R = 0.75),
    #     xi0 = 1.004;  cylindrical, gamma = 5/3: alpha = 0.5643 (Kamm & Timmes) -> xi0 = 1.1538;
    #   planar, gamma = 1.4: alpha = 0.5385 (Kamm & Timmes, E in the half space x > 0,
    #     E = 0.0673185 -> R = 0.5); with E the whole plane's energy here, alpha is twice that.
    cases = [  # nu, gamma, xi0_ref, alpha_ref, asserted
        (3, 1.4, 1.033, 0.851, True),
        (3, 5.0 / 3.0, 1.152, 0.4936, True),
        (2, 1.4, 1.004, 0.9840, False),
        (2, 5.0 / 3.0, 0.5643 ** -0.25, 0.5643, False),
        (1, 1.4, (2 * 0.5385) ** (-1 / 3), 2 * 0.5385, False),
    ]
    print(f"{'nu':>3} {'gamma':>8} {'alpha':>10} {'xi0':>9} {'lam_core':>9} {'mass*nu-1':>10}"
          "   literature (relative difference)")
    ok = True
    for nu, gamma, x_ref, a_ref, asserted in cases:
        sol = solution(gamma, nu)
        ex = sol["xi0"] / x_ref - 1.0
        ea = sol["alpha"] / a_ref - 1.0
        note = f"xi0 {x_ref:.4f} ({ex:+.1e}), alpha {a_ref:.4f} ({ea:+.1e})"
        if asserted:
            good = abs(ex) < 5e-3 and abs(ea) < 5e-3
            note += "  [asserted < 0.5%: " + ("ok" if good else "FAIL") + "]"
            ok = ok and good
        print(f"{nu:>3} {gamma:>8.5f} {sol['alpha']:>10.6f} {sol['xi0']:>9.6f} "
              f"{sol['lam_core']:>9.2e} {sol['mass'] * nu - 1:>10.1e}   {note}")
        assert abs(sol["mass"] * nu - 1.0) < 1e-5, "mass integral check failed"
    # step-size convergence of alpha
    a1 = solution(5.0 / 3.0, 2, n_steps=2000)["alpha"]
    a2 = solution(5.0 / 3.0, 2)["alpha"]
    print(f"convergence (nu=2, gamma=5/3): alpha(2000 steps) - alpha(4000 steps) = {a1 - a2:.1e}")
    # energy and mass back from profile() at t = 1, E = rho0 = 1
    for nu, gamma in [(2, 5.0 / 3.0), (3, 1.4), (1, 1.4)]:
        R = shock_radius(1.0, 1.0, 1.0, gamma, nu)
        r = np.linspace(0.0, R, 400001)
        rho, v, p = profile(r, 1.0, 1.0, 1.0, gamma, nu)
        geo = _SIGMA[nu] * r ** (nu - 1)
        f = (0.5 * rho * v**2 + p / (gamma - 1.0)) * geo
        E = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r)))
        f = rho * geo
        M = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(r))) / (_SIGMA[nu] * R**nu / nu)
        print(f"from profile(), nu={nu} gamma={gamma:.4g}: E = {E:.6f} (1), swept mass = {M:.6f} (1)")
        assert abs(E - 1.0) < 1e-3 and abs(M - 1.0) < 1e-3
    assert ok, "nu = 3 alpha/xi0 differ from the literature by more than 0.5%"
    x = xi0(5.0 / 3.0, 2)
    print(f"\nnu=2 (cylindrical), gamma=5/3: xi0 = {x:.5f}   alpha = {alpha(5.0 / 3.0, 2):.5f}"
          f"   (R = {x:.5f} (E t^2/rho0)^(1/4))")
    print("self-test passed")


if __name__ == "__main__":
    _self_test()
