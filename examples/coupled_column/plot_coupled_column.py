#!/usr/bin/env python3
"""Plot a coupled DEM-FE run: settlement and interface forces against time.

    /usr/bin/python3 examples/coupled_column/plot_coupled_column.py OUTPUT_DIRECTORY [H M AREA]

OUTPUT_DIRECTORY is Coupled/Output/Directory (it holds monitors.csv). With the subgrade's
thickness H (m), its constrained modulus M (Pa) and the loaded area (m^2), the closed form
q(t) H / M of the subgrade's settlement is drawn too. Writes coupled_column.png there.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_monitors(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def main():
    if len(sys.argv) not in (2, 5):
        sys.exit(__doc__)
    directory = sys.argv[1]
    path = os.path.join(directory, "monitors.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_coupled_column.py: {path} does not exist (did the run finish?)")
    m = read_monitors(path)
    t = [1e3 * x for x in m["time_s"]]

    fig, (top, middle, bottom) = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    top.plot(t, m["surface_settlement_mm"], label="top surface (centre)")
    top.plot(t, m["roof_settlement_mm"], label="DEM zone roof (mean)")
    top.plot(t, m["floor_settlement_mm"], label="DEM zone floor = subgrade top (mean)")
    if len(sys.argv) == 5:
        h, modulus, area = (float(x) for x in sys.argv[2:5])
        closed = [1e3 * (-load / area) * h / modulus for load in m["surface_load_z_N"]]
        top.plot(t, closed, "k:", label="q H / M of the subgrade (closed form)")
    top.set_ylabel("settlement (mm)")
    top.legend(loc="lower right", fontsize=8)
    top.grid(alpha=0.3)

    middle.plot(t, [-x for x in m["surface_load_z_N"]], label="surface load (down)")
    middle.plot(t, [-x for x in m["floor_force_z_N"]], label="grains on the zone floor (down)")
    middle.plot(t, m["roof_force_z_N"], "--", label="grains on the zone roof (up)")
    middle.plot(t, m["dem_wall_force_z_N"], label="sum over all FE faces (z)")
    middle.set_ylabel("force (N)")
    middle.legend(loc="upper right", fontsize=8)
    middle.grid(alpha=0.3)

    bottom.plot(t, m["load_work_J"], label="work of the surface load")
    bottom.plot(t, m["fe_interface_work_J"], label="interface work on the FE")
    bottom.plot(t, m["dem_interface_work_J"], "--", label="DEM work on the FE faces")
    bottom.plot(t, m["interface_energy_error_J"], label="interface energy error")
    bottom.set_xlabel("time (ms)")
    bottom.set_ylabel("energy (J)")
    bottom.legend(loc="upper left", fontsize=8)
    bottom.grid(alpha=0.3)

    fig.suptitle("Coupled DEM-FE column")
    fig.tight_layout()
    out = os.path.join(directory, "coupled_column.png")
    fig.savefig(out, dpi=120)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
