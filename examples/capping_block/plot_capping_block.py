#!/usr/bin/env python3
"""Plot the coupled capping block under its cyclic sleeper-like load.

    /usr/bin/python3 examples/capping_block/plot_capping_block.py OUTPUT_DIRECTORY FREQUENCY

OUTPUT_DIRECTORY is Coupled/Output/Directory (it holds monitors.csv); FREQUENCY is the load's
f_L in Hz (FE domain/Load/Frequency). Writes capping_block.png there: the load, the settlement
of the surface under the sleeper and of the DEM zone's roof and floor, and the forces on the
zone's faces and the FE base, against time. Prints the settlement at each load minimum
(t = k / f_L): what stays after each cycle.
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# monitors.csv is the coupled mode's one format: read it as the column's plot does.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "coupled_column"))
from plot_coupled_column import read_monitors  # noqa: E402


def value_at(times, values, t):
    """Linear interpolation of values(times) at t (times ascending)."""
    for k in range(1, len(times)):
        if times[k] >= t:
            w = (t - times[k - 1]) / (times[k] - times[k - 1])
            return (1 - w) * values[k - 1] + w * values[k]
    return values[-1]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    directory, frequency = sys.argv[1], float(sys.argv[2])
    path = os.path.join(directory, "monitors.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_capping_block.py: {path} does not exist (did the run finish?)")
    if frequency <= 0:
        sys.exit("plot_capping_block.py: FREQUENCY must be > 0 Hz")
    m = read_monitors(path)
    time = m["time_s"]
    t = [1e3 * x for x in time]

    print("settlement at the load minima (mm): t, surface under the sleeper, zone roof, zone floor")
    k = 0
    while k / frequency <= time[-1] + 1e-12:
        tk = k / frequency
        print(f"  {1e3 * tk:7.1f} ms  {value_at(time, m['surface_settlement_mm'], tk):9.5f}"
              f"  {value_at(time, m['roof_settlement_mm'], tk):9.5f}  {value_at(time, m['floor_settlement_mm'], tk):9.5f}")
        k += 1

    fig, (top, middle, bottom) = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    top.plot(t, [-x for x in m["surface_load_z_N"]], label="sleeper load (down)")
    top.set_ylabel("load (N)")
    top.legend(loc="upper left", fontsize=8)
    top.grid(alpha=0.3)

    middle.plot(t, m["surface_settlement_mm"], label="top surface under the sleeper (centre)")
    middle.plot(t, m["roof_settlement_mm"], label="DEM zone roof (mean)")
    middle.plot(t, m["floor_settlement_mm"], label="DEM zone floor = subgrade top (mean)")
    middle.set_ylabel("settlement (mm)")
    middle.legend(loc="upper left", fontsize=8)
    middle.grid(alpha=0.3)

    bottom.plot(t, [-x for x in m["floor_force_z_N"]], label="grains on the zone floor (down)")
    bottom.plot(t, m["roof_force_z_N"], "--", label="grains on the zone roof (up)")
    bottom.plot(t, m["support_reaction_z_N"], label="FE base reaction (up)")
    bottom.set_xlabel("time (ms; before 0: settling under gravity)")
    bottom.set_ylabel("force (N)")
    bottom.legend(loc="upper left", fontsize=8)
    bottom.grid(alpha=0.3)

    fig.suptitle("Coupled capping block with a geogrid, cyclic sleeper-like load")
    fig.tight_layout()
    out = os.path.join(directory, "capping_block.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
