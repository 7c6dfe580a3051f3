#!/usr/bin/env python3
"""Plots of an Interlock direct shear study, like the seed's Fig. 5a/5b, 6 and 7.

    /usr/bin/python3 examples/direct_shear/plot_direct_shear.py OUTPUT_DIRECTORY

OUTPUT_DIRECTORY is the scenario's Simulation/Output directory: it holds summary.csv and one
directory per test with series.csv and profiles.csv. Writes into it:
  fig5a_stress_ratio.png   tau/sigma_n against shear strain, all tests
  fig5b_normal_strain.png  normal strain (dilation positive) against shear strain
  fig6_force_profile.png   mean normal contact force with height, profile nearest 5 % strain
  fig7_fabric.png          fabric components F_zz (the seed's F_11), F_xx, F_yy against strain
  geogrid_bonds.png        largest bond force and rib strain of the geogrids against strain
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    """Rows of a CSV file with '#' comment lines, as dicts of floats (or strings)."""
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    rows = []
    for row in csv.DictReader(lines):
        parsed = {}
        for key, value in row.items():
            try:
                parsed[key] = float(value)
            except ValueError:
                parsed[key] = value
        rows.append(parsed)
    return rows


def column(rows, key):
    return [r[key] for r in rows]


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = sys.argv[1]
    summary_path = os.path.join(root, "summary.csv")
    if not os.path.exists(summary_path):
        sys.exit(f"plot_direct_shear: {summary_path} not found: run the direct shear scenario first "
                 "(a failed run leaves FAILED.txt instead).")
    tests = [r["test"] for r in read_csv(summary_path)]
    series = {t: read_csv(os.path.join(root, t, "series.csv")) for t in tests}
    profiles = {t: read_csv(os.path.join(root, t, "profiles.csv")) for t in tests}
    style = {"unreinforced": "k", "BG1": "tab:blue", "BG2": "tab:orange", "TG1": "tab:red", "custom": "tab:green"}
    dashes = ["-", "--", ":", "-."]
    stresses = sorted({t.split("_")[1] for t in tests}, key=lambda s: float(s.replace("kPa", "")))

    def line(t):
        config, stress = t.split("_")
        return dict(color=style.get(config, "tab:gray"), linestyle=dashes[stresses.index(stress) % len(dashes)],
                    label=f"{config}, {stress.replace('kPa', ' kPa')}")

    for name, key, ylabel in [("fig5a_stress_ratio.png", "tau_over_sigma_n", "shear stress ratio τ/σn"),
                              ("fig5b_normal_strain.png", "normal_strain", "normal strain εn (dilation +) [%]")]:
        fig, ax = plt.subplots(figsize=(6.4, 4.4))
        for t in tests:
            s = series[t]
            y = column(s, key)
            if key == "normal_strain":
                y = [100 * v for v in y]
            ax.plot([100 * v for v in column(s, "shear_strain")], y, **line(t))
        ax.set_xlabel("shear strain εs [%]")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(root, name), dpi=130)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(5.2, 5.6))
    for t in tests:
        rows = profiles[t]
        if not rows:
            continue
        strains = sorted({r["shear_strain"] for r in rows})
        target = min(strains, key=lambda e: abs(e - 0.05))
        chosen = [r for r in rows if r["shear_strain"] == target and r["n_contacts"] > 0]
        ax.plot(column(chosen, "mean_normal_force_N"), column(chosen, "height_above_plane_mm"), marker="o",
                markersize=3, **line(t))
        ax.set_title(f"at shear strain {100 * target:.1f} %", fontsize=9)
    ax.axhline(0, color="gray", linewidth=0.8)
    ax.set_xlabel("mean normal contact force [N]")
    ax.set_ylabel("height above the shear plane [mm]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(root, "fig6_force_profile.png"), dpi=130)
    plt.close(fig)

    fig, axes = plt.subplots(1, len(tests), figsize=(3.2 * len(tests), 3.6), sharey=True, squeeze=False)
    for ax, t in zip(axes[0], tests):
        s = series[t]
        strain = [100 * v for v in column(s, "shear_strain")]
        for key, colour, label in [("F_zz", "tab:red", "F_zz (vertical, seed F_11)"), ("F_xx", "tab:blue", "F_xx (shear)"),
                                   ("F_yy", "tab:green", "F_yy")]:
            ax.plot(strain, column(s, key), color=colour, label=label)
        ax.set_title(t.replace("_", ", "), fontsize=9)
        ax.set_xlabel("shear strain [%]")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("fabric component")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(root, "fig7_fabric.png"), dpi=130)
    plt.close(fig)

    reinforced = [t for t in tests if not t.startswith("unreinforced")]
    if reinforced:
        fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 3.6))
        for t in reinforced:
            s = series[t]
            strain = [100 * v for v in column(s, "shear_strain")]
            a.plot(strain, column(s, "bond_max_force_N"), **line(t))
            b.plot(strain, [100 * v for v in column(s, "rib_max_strain")], **line(t))
            if s and "parallel_broken_bonds" in s[0]:  # series written before 2026-12-20 lack it
                c.plot(strain, column(s, "parallel_broken_bonds"), **line(t))
        a.set_xlabel("shear strain [%]")
        a.set_ylabel("largest bond force [N]")
        b.set_xlabel("shear strain [%]")
        b.set_ylabel("largest rib strain [%]")
        c.set_xlabel("shear strain [%]")
        c.set_ylabel("bonds with the parallel part broken")
        for ax in (a, b, c):
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(root, "geogrid_bonds.png"), dpi=130)
        plt.close(fig)
    print(f"plot_direct_shear: wrote fig5a_stress_ratio.png, fig5b_normal_strain.png, fig6_force_profile.png, "
          f"fig7_fabric.png{', geogrid_bonds.png' if reinforced else ''} into {root}")


if __name__ == "__main__":
    main()
