#!/usr/bin/env python3
"""Plots of an `interlock diagnose` report directory.

  /usr/bin/python3 examples/diagnose/plot_diagnose.py OUTPUT_DIRECTORY

overlay.png: per condition (its replicate tests together), tau/sigma_n, normal strain (and the
base stress ratio where the data have it) against shear strain, measured (points)
against the baseline's realisations (thin) and the extended model (thick), if a cause was named.
candidates.png: the share of the discrepancy each candidate's signature explains, and the
held-out error before and after each fitted candidate.
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def title(test):
    """A condition's replicates ("a_1 + a_2 + ...") by their common stem and their number."""
    ids = test.split(" + ")
    if len(ids) == 1:
        return test
    stem = os.path.commonprefix(ids).rstrip("_-")
    return f"{stem or ids[0]} ({len(ids)} replicates)"


def main(directory):
    curves = defaultdict(lambda: defaultdict(lambda: ([], [], [], [])))
    with open(os.path.join(directory, "curves.csv")) as f:
        for row in csv.DictReader(f):
            c = curves[row["test"]][row["kind"]]
            c[0].append(100 * float(row["shear_strain"]))
            c[1].append(float(row["stress_ratio"]))
            c[2].append(100 * float(row["normal_strain"]))
            c[3].append(float(row.get("base_stress_ratio", "nan")))
    tests = sorted(curves)
    has_base = any(v == v for t in tests for k in curves[t] if k.startswith("measured") for v in curves[t][k][3])
    rows = 3 if has_base else 2
    fig, axes = plt.subplots(rows, len(tests), figsize=(4 * len(tests), 3.2 * rows + 0.1), squeeze=False, sharex=True)
    for j, test in enumerate(tests):
        for kind, (x, ratio, normal, base) in sorted(curves[test].items()):
            if kind.startswith("measured"):  # replicates: measured, measured_2, ...
                style = dict(ls="none", marker="o", ms=3, color="k", label="measured" if kind == "measured" else None)
            elif kind.startswith("extended"):
                style = dict(lw=1.6, color="C3", label="extended model" if kind == "extended_1" else None)
            else:
                style = dict(lw=0.9, color="C0", alpha=0.7, label="baseline" if kind == "baseline_1" else None)
            axes[0][j].plot(x, ratio, **style)
            axes[1][j].plot(x, normal, **style)
            if has_base:
                axes[2][j].plot(x, base, **style)
        axes[0][j].set_title(title(test), fontsize=10)
        axes[rows - 1][j].set_xlabel("shear strain (%)")
    axes[0][0].set_ylabel("τ/σn")
    axes[1][0].set_ylabel("normal strain (%, dilation +)")
    if has_base:
        axes[2][0].set_ylabel("σ base / σn")
    axes[0][0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "overlay.png"), dpi=110)

    rows = list(csv.DictReader(open(os.path.join(directory, "candidates.csv"))))
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    names = [r["candidate"] for r in rows]
    a.barh(names, [100 * float(r["explained"]) for r in rows],
           color=["C3" if r["named"] == "1" else "C0" for r in rows])
    a.set_xlabel("discrepancy explained by the signature (%)")
    a.invert_yaxis()
    fitted = [r for r in rows if r["fitted"] == "1"]
    if fitted:
        y = range(len(fitted))
        b.barh([i - 0.2 for i in y], [float(r["held_out_before"]) for r in fitted], height=0.4, label="baseline")
        b.barh([i + 0.2 for i in y], [float(r["held_out_after"]) for r in fitted], height=0.4, label="fitted")
        b.set_yticks(list(y))
        b.set_yticklabels([r["candidate"] for r in fitted])
        b.invert_yaxis()
        b.legend(fontsize=8)
    b.set_xlabel("held-out error (scatters)")
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "candidates.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
