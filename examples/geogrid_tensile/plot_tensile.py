#!/usr/bin/python3
"""Plot a geogrid tensile test: force per metre against strain, with the calibration targets.

    plot_tensile.py OUTPUT_DIRECTORY [PNG]

Reads OUTPUT_DIRECTORY/tensile.csv and, when present, calibration.csv (targets of a
calibration run); writes PNG (default OUTPUT_DIRECTORY/tensile.png).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    directory = sys.argv[1]
    png = sys.argv[2] if len(sys.argv) > 2 else os.path.join(directory, "tensile.png")
    rows = read_rows(os.path.join(directory, "tensile.csv"))
    strain = [100.0 * float(r["strain"]) for r in rows]
    force = [float(r["force_kN_per_m"]) for r in rows]

    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(strain, force, "-", color="tab:blue", label="simulated strip")
    calibration = os.path.join(directory, "calibration.csv")
    if os.path.exists(calibration):
        targets = [r for r in read_rows(calibration) if r["strain"] != "ultimate"]
        ax.plot([100.0 * float(r["strain"]) for r in targets], [float(r["target_kN_per_m"]) for r in targets],
                "o", color="tab:red", label="target (data sheet)")
        for r in read_rows(calibration):
            if r["strain"] == "ultimate":
                ax.axhline(float(r["target_kN_per_m"]), color="tab:red", ls="--", lw=1, label="target ultimate")
    ax.set_xlabel("strain (%)")
    ax.set_ylabel("tensile force (kN/m)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend()
    with open(os.path.join(directory, "summary.txt")) as f:
        ax.set_title(f.readline().lstrip("# ").strip() + "\n" + f.readline().strip(), fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print("wrote", png)


if __name__ == "__main__":
    main()
