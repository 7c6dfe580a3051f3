#!/usr/bin/env python3
"""Model problem of the DEM-FE exchange (docs/coupling.md, "Time stepping").

    python3 scripts/coupling_stability_model.py

An FE node of mass m (average-acceleration Newmark, own spring k_fe) touches a grain of mass
m_s through a contact spring k; the grain hangs on a second spring k_2 and is integrated by
velocity Verlet with N sub-steps per FE step. Two exchanges:
  fe_first  - the FE steps first, loaded by the last interval's mean contact force; the wall
              moves linearly between the two FE states (exact compatibility, lagged force);
  dem_first - the wall moves to the predicted FE position u + dt v + dt^2 a / 2 over the
              interval; the interval's impulse (trapezoidal) loads the FE step as a constant
              force (what coupling::Interface does).
Prints the largest total energy over 20000 FE steps relative to the initial one (inf:
diverged). Units are scaled: m = k = 1.
"""


def run(dt_fe, n_sub, scheme, steps=20000, m=1.0, ms=0.3, k=1.0, k2=1.0, kfe=0.5):
    u, v, w, xs, vs = 0.1, 0.0, 0.1, 0.0, 0.0

    def energy():
        return 0.5 * m * v * v + 0.5 * kfe * u * u + 0.5 * ms * vs * vs + 0.5 * k * (w - xs) ** 2 + 0.5 * k2 * xs * xs

    a = (k * (xs - w) - kfe * u) / m
    e0, e_max = energy(), 1.0
    dt = dt_fe / n_sub
    fs = k * (w - xs) - k2 * xs
    f_last = k * (xs - w)

    def newmark(u, v, a, force):
        # Average acceleration with a force constant over the step (jump at its start).
        a_start = (force - kfe * u) / m
        u1 = (u + dt_fe * v + dt_fe * dt_fe / 4 * (a_start + force / m)) / (1 + dt_fe * dt_fe / 4 * kfe / m)
        a1 = (force - kfe * u1) / m
        return u1, v + dt_fe / 2 * (a_start + a1), a1

    for _ in range(steps):
        if scheme == "dem_first":
            target = u + dt_fe * v + 0.5 * dt_fe * dt_fe * a
        else:
            u, v, a = newmark(u, v, a, f_last)
            target = u
        impulse, start = 0.0, w
        for s in range(n_sub):
            w0 = start + (target - start) * s / n_sub
            w1 = start + (target - start) * (s + 1) / n_sub
            impulse += 0.5 * dt * k * (xs - w0)
            vs += 0.5 * dt * fs / ms
            xs += dt * vs
            fs = k * (w1 - xs) - k2 * xs
            impulse += 0.5 * dt * k * (xs - w1)
            vs += 0.5 * dt * fs / ms
        w = target
        if scheme == "dem_first":
            u, v, a = newmark(u, v, a, impulse / dt_fe)
        else:
            f_last = impulse / dt_fe
        ratio = energy() / e0
        if not ratio < 1e6:
            return float("inf")
        e_max = max(e_max, ratio)
    return e_max


if __name__ == "__main__":
    print("N  dt_F   dem_first  fe_first   (max E / E0; the grain's omega is 2.58)")
    for n_sub in (1, 5, 20):
        for dt_fe in (0.05, 0.2, 0.5, 0.8):
            if dt_fe / n_sub > 0.6:
                continue
            print(f"{n_sub:<2} {dt_fe:<6} {run(dt_fe, n_sub, 'dem_first'):<10.4g} {run(dt_fe, n_sub, 'fe_first'):.4g}")
