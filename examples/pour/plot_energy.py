#!/usr/bin/env python3
"""Plot the energy terms of a granular-box run (series.csv) against time.

usage: plot_energy.py series.csv energy.png
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(series, png):
    with open(series) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time_s"]) for r in rows]
    col = lambda name: [float(r[name]) for r in rows]  # noqa: E731
    grav0 = float(rows[0]["gravitational_J"])
    released = [grav0 - g for g in col("gravitational_J")]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(t, released, "k-", label="gravitational energy released")
    ax.plot(t, [a + b for a, b in zip(col("kinetic_J"), col("rotational_J"))], label="kinetic")
    ax.plot(t, col("friction_J"), label="dissipated: friction")
    ax.plot(t, col("viscous_J"), label="dissipated: viscous damping")
    ax.plot(t, col("local_damping_J"), label="dissipated: local damping")
    ax.plot(t, col("elastic_J"), label="elastic (contact springs)")
    ax.plot(t, col("energy_error_J"), "r--", label="balance error")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("energy (J)")
    ax.set_title("Energy balance of the pour")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"wrote {png}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
