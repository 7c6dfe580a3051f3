#!/usr/bin/env python3
"""Plot a coupled DEM-FE run: settlement and interface forces against time.

    /usr/bin/python3 examples/coupled_column/plot_coupled_column.py OUTPUT_DIRECTORY [H M AREA [P0 RHO]]

OUTPUT_DIRECTORY is Coupled/Output/Directory (it holds monitors.csv). With the subgrade's
thickness H (m), its constrained modulus M (Pa) and the loaded area (m^2), the closed form
q(t) H / M of the subgrade's settlement is drawn too; with gravity, give also the weight per
area of what rests on the subgrade P0 (Pa: the FE layer and the grains above it) and the
subgrade's density RHO (kg/m^3): the closed form adds f(t) (P0 H + RHO g H^2 / 2) / M, f the
gravity factor of the settling (negative times). Writes coupled_column.png there.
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
    if len(sys.argv) not in (2, 5, 7):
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
    if len(sys.argv) >= 5:
        h, modulus, area = (float(x) for x in sys.argv[2:5])
        p0, rho = (float(x) for x in sys.argv[5:7]) if len(sys.argv) == 7 else (0.0, 0.0)
        own = (p0 * h + 0.5 * rho * 9.81 * h * h) / modulus
        factor = m.get("gravity_factor", [0.0] * len(t))
        closed = [1e3 * (f * own + (-load / area) * h / modulus) for f, load in zip(factor, m["surface_load_z_N"])]
        label = "(f P0 H + f rho g H^2/2 + q H) / M" if rho > 0 else "q H / M"
        top.plot(t, closed, "k:", label=label + " of the subgrade (closed form)")
    top.set_ylabel("settlement (mm)")
    top.legend(loc="upper left", fontsize=8)
    top.grid(alpha=0.3)

    middle.plot(t, [-x for x in m["surface_load_z_N"]], label="surface load (down)")
    middle.plot(t, [-x for x in m["floor_force_z_N"]], label="grains on the zone floor (down)")
    middle.plot(t, m["roof_force_z_N"], "--", label="grains on the zone roof (up)")
    middle.plot(t, m["dem_wall_force_z_N"], label="sum over all FE faces (z)")
    if "support_reaction_z_N" in m:
        middle.plot(t, m["support_reaction_z_N"], label="FE base reaction (up)")
    middle.set_ylabel("force (N)")
    middle.legend(loc="upper right", fontsize=8)
    middle.grid(alpha=0.3)

    bottom.plot(t, m["load_work_J"], label="work of the loads (surface, FE weight)")
    bottom.plot(t, m["fe_interface_work_J"], label="interface work on the FE")
    bottom.plot(t, m["dem_interface_work_J"], "--", label="DEM work on the FE faces")
    bottom.plot(t, m["interface_energy_error_J"], label="interface energy error")
    bottom.set_xlabel("time (ms; before 0: settling under gravity)")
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
