"""A foam bar shot written by a program that shares no code with blastlab (issue 50).

The specimen is the seed's Fig 4.1 foam (Eq 4.1: E 90 MPa, A 0.0294, alpha 1.5, eps_p0 0.024;
unloading parallel to the elastic line), 10 mm long and 15 mm across, between the two 20 mm
aluminium bars of blastlab's built-in AL20 (E 71.7 GPa, rho 2810 kg/m3, incident gauge 1.0 m
and transmitted gauge 0.5 m from the specimen, half bridges of gauge factor 2.1 at 10 V).

The specimen is taken massless (its two faces carry one force F = A_s sigma(eps); its
inertia is what this leaves out): with identical bars the incident face moves at
c (eps_i - eps_r) and the transmitted face at c eps_t, eps_r = (F - F_i) / (E A),
eps_t = F / (E A), so the strain obeys d eps / dt = 2 (F_i - F) / (rho c A L), integrated
here by the classical Runge-Kutta method at 5 ns. The gauges see the incident wave, the
reflected one 2 x_i / c later and the transmitted one x_i / c + x_t / c after the incident,
with noise of 2 uV on each channel, sampled at 1 MHz.

Writes a comma-separated export with a units row (`time,incident,transmitted` / `s,V,V`),
as a DAQ's export, not blastlab's own layout.

    python tests/python/bar_shot.py fixtures/shpb/al-foam-351.csv
"""

import sys

import numpy as np

E_BAR, RHO_BAR, D_BAR = 71.7e9, 2810.0, 0.020
X_I, X_T = 1.0, 0.5
STRAIN_PER_VOLT = 2.0 / (2.1 * 10.0)
E, A, ALPHA, EPS_P0 = 9e7, 0.0294, 1.5, 0.024
L_S, D_S = 0.010, 0.015
FS = 1e6
AMP = 2.2e-3  # incident strain
RISE, PLATEAU = 20e-6, 250e-6
T0 = 400e-6  # the incident foot at its gauge
N = 3000


def envelope(eps):
    if eps <= EPS_P0:
        return E * eps
    return E * EPS_P0 - A * E * (1 - EPS_P0) ** -ALPHA + A * E * (1 - eps) ** -ALPHA


def stress(eps, eps_max):
    """Eq 4.1 with unloading and reloading parallel to the elastic line below the critical
    point (eps_max, envelope(eps_max))."""
    if eps >= eps_max:
        return envelope(eps)
    return max(envelope(eps_max) + E * (eps - eps_max), 0.0)


def incident(t):
    t = t - T0
    if t <= 0:
        return 0.0
    if t < RISE:
        return AMP * t / RISE
    if t < RISE + PLATEAU:
        return AMP
    if t < 2 * RISE + PLATEAU:
        return AMP * (1 - (t - RISE - PLATEAU) / RISE)
    return 0.0


def main(out):
    c = np.sqrt(E_BAR / RHO_BAR)
    a_b = np.pi * D_BAR**2 / 4
    a_s = np.pi * D_S**2 / 4
    k = E_BAR * a_b
    z = RHO_BAR * c * a_b
    # the specimen's force history on the face's own clock (t = 0: the foot at the face)
    h = 5e-9
    steps = int(round(400e-6 / h))
    eps, eps_max = 0.0, 0.0
    force = np.zeros(steps + 1)
    for n in range(steps):
        t = n * h

        def rate(t, e):
            return 2 * (k * incident(t + T0) - a_s * stress(e, max(eps_max, e))) / (z * L_S)

        k1 = rate(t, eps)
        k2 = rate(t + h / 2, eps + h / 2 * k1)
        k3 = rate(t + h / 2, eps + h / 2 * k2)
        k4 = rate(t + h, eps + h * k3)
        eps += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        eps_max = max(eps_max, eps)
        force[n + 1] = a_s * stress(eps, eps_max)
    f_at = lambda t: np.interp(t, np.arange(steps + 1) * h, force, left=0.0, right=force[-1])
    t = np.arange(N) / FS
    eps_i = np.array([incident(v) for v in t])
    # the reflected wave at the incident gauge: (F - F_i) / k, 2 x_i / c after the incident
    tr = t - 2 * X_I / c
    eps_r = np.where(tr > T0, (f_at(tr - T0) - k * np.array([incident(v) for v in tr])) / k, 0.0)
    tt = t - X_I / c - X_T / c
    eps_t = np.where(tt > T0, f_at(tt - T0) / k, 0.0)
    rng = np.random.default_rng(50)
    v_i = (eps_i + eps_r) / STRAIN_PER_VOLT + 2e-6 * rng.standard_normal(N)
    v_t = eps_t / STRAIN_PER_VOLT + 2e-6 * rng.standard_normal(N)
    with open(out, "w") as f:
        f.write("time,incident,transmitted\n")
        f.write("s,V,V\n")
        for j in range(N):
            f.write(f"{t[j]:.7e},{v_i[j]:.7e},{v_t[j]:.7e}\n")


if __name__ == "__main__":
    main(sys.argv[1])
