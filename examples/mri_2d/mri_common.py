"""What the mri_2d scripts share: the m = 4 channel-mode amplitude of a snapshot, the B_z
boundary-noise measure, linear ideal-MRI theory and a least-squares growth rate."""

import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "common"))
import vpmhd_snap  # noqa: E402

Q, OMEGA = 1.5, 1.0
M_FASTEST = 4
B0 = np.sqrt(15.0) / (8.0 * np.pi * M_FASTEST)


def theory_rate(k, b0=B0, q=Q, omega=OMEGA):
    """Growth rate of the ideal-MRI channel mode (k_x = 0, incompressible) of vertical wavenumber
    k in a uniform vertical field b0: s^4 + s^2 (kappa^2 + 2 w^2) + w^2 (w^2 - 2 q Omega^2) = 0."""
    w2 = (k * b0) ** 2
    kap2 = 2.0 * (2.0 - q) * omega ** 2
    b, c = kap2 + 2.0 * w2, w2 * (w2 - 2.0 * q * omega ** 2)
    s2 = (-b + np.sqrt(b * b - 4.0 * c)) / 2.0
    return np.sqrt(max(s2, 0.0))


def channel_amplitude(snap, m=M_FASTEST):
    """|sum V B_x exp(-i k y)| with k = 2 pi m / L_y: the channel mode's radial field."""
    k = 2.0 * np.pi * m / snap["BoxSize"][1]
    y = snap["Coordinates"][:, 1]
    return abs(np.sum(snap["Volume"] * snap["MagneticField"][:, 0] * np.exp(-1j * k * y)))


def fitted_rate(t, a):
    """Least-squares slope of ln a against t."""
    return float(np.polyfit(np.asarray(t), np.log(np.asarray(a)), 1)[0])


def boundary_noise(snap, n_h=2.0):
    """rms of B_z (the paper's B2) within n_h smoothing lengths of the shear-periodic x boundary
    over its rms in the rest of the box."""
    x = snap["Coordinates"][:, 0] % snap["BoxSize"][0]
    Lx = snap["BoxSize"][0]
    h = np.median(snap["SmoothingLength"])
    bz = snap["MagneticField"][:, 2]
    edge = np.minimum(x, Lx - x) < n_h * h
    return float(np.sqrt(np.mean(bz[edge] ** 2)) / np.sqrt(np.mean(bz[~edge] ** 2)))
