#!/usr/bin/env python3
"""Statistics over several realisations of one direct shear study (e.g. one run per Specimen/Seed).

    /usr/bin/python3 examples/direct_shear/ensemble.py OUTPUT_DIRECTORY RUN_DIRECTORY RUN_DIRECTORY...

Each RUN_DIRECTORY is one run's Simulation/Output directory (summary.csv and one directory per
test with series.csv). A single test's peak is one realisation of a chaotic system: in the
default tier the control's peak tau/sigma_n spans 1.3-1.8 over three seeds. This script puts a
standard error on each figure and says which differences between configurations the runs
resolve. Writes into OUTPUT_DIRECTORY:
  ensemble.csv   per test and quantity: n, mean, standard error, min, max
  pairs.csv      per pair of tests at one sigma_n and quantity: the paired difference (the runs
                 share their lower layer and grains), its standard error, t, how many runs
                 order the pair each way, the sign test's two-sided p, and whether the order
                 is resolved: |t| above the two-sided 95 % quantile of Student's t with n - 1
                 degrees of freedom, and p below 0.05 (so that one outlier cannot decide)
  ensemble.md    both as tables
  ensemble_peaks.png   peak tau/sigma_n and max dilation of every run, with mean +- s.e.
  ensemble_curves.png  mean tau/sigma_n and normal strain against shear strain, +- s.e. bands
"""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from plot_direct_shear import read_csv  # noqa: E402  (beside this script)

# Quantities of summary.csv, with the label the tables give them.
QUANTITIES = [
    ("peak_tau_over_sigma_n", "peak tau/sigma_n"),
    ("strain_at_peak", "strain at peak"),
    ("residual_tau_over_sigma_n", "residual tau/sigma_n"),
    ("max_dilation", "max dilation"),
    ("peak_dilation_angle_deg", "peak dilation angle (deg)"),
    ("efficiency_alpha", "alpha"),
    ("interface_force_N", "interface force (N)"),
    ("zone_depth_mm", "zone depth (mm)"),
    ("porosity", "porosity"),
]
# Computed from each test's series.csv: the range of F_zz (the seed's F_11) over the test.
FABRIC_SPAN = ("fabric_span_F_zz", "F_zz span")
# The quantities whose order between configurations pairs.csv reports.
PAIRED = ["peak_tau_over_sigma_n", "max_dilation", "interface_force_N", FABRIC_SPAN[0]]

# Two-sided 95 % quantiles of Student's t by degrees of freedom; between and beyond the listed
# ones the next smaller is used (conservative: 2.000 above 60).
T_975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262,
         10: 2.228, 11: 2.201, 12: 2.179, 13: 2.160, 14: 2.145, 15: 2.131, 16: 2.120, 17: 2.110,
         18: 2.101, 19: 2.093, 20: 2.086, 25: 2.060, 30: 2.042, 40: 2.021, 60: 2.000}


def t_quantile(dof):
    """The two-sided 95 % quantile of Student's t, from the table (the next smaller dof listed)."""
    listed = [d for d in T_975 if d <= dof]
    return T_975[max(listed)] if listed else float("inf")


def sign_test_p(up, down):
    """Two-sided p of the sign test: the chance of a split at least this uneven by coin flips."""
    n = up + down
    if n == 0:
        return 1.0
    tail = sum(math.comb(n, k) for k in range(min(up, down) + 1)) / 2 ** n
    return min(1.0, 2 * tail)


def fail(message):
    sys.exit("ensemble: " + message)


def mean_se(values):
    """Mean and standard error of the mean (sample standard deviation / sqrt(n))."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, float("nan")
    var = sum((v - mean) ** 2 for v in values) / (n - 1)
    return mean, math.sqrt(var / n)


def read_run(directory):
    """{test: {quantity: value}} of one run, and {test: series rows}."""
    summary_path = os.path.join(directory, "summary.csv")
    if not os.path.exists(summary_path):
        fail(f"{summary_path} not found: give the Output directory of a finished direct shear run "
             "(a failed run leaves FAILED.txt instead).")
    tests, series = {}, {}
    for row in read_csv(summary_path):
        name = row["test"]
        values = {key: row[key] for key, _ in QUANTITIES if isinstance(row.get(key), float)}
        series_path = os.path.join(directory, name, "series.csv")
        if os.path.exists(series_path):
            series[name] = read_csv(series_path)
            f_zz = [r["F_zz"] for r in series[name] if isinstance(r.get("F_zz"), float)]
            if f_zz:
                values[FABRIC_SPAN[0]] = max(f_zz) - min(f_zz)
        tests[name] = values
    return tests, series


def fmt(x):
    return "nan" if math.isnan(x) else f"{x:.4g}"


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    out, run_dirs = sys.argv[1], sys.argv[2:]
    if len(set(os.path.realpath(d) for d in run_dirs)) != len(run_dirs):
        fail("a run directory is given twice: each realisation must count once.")
    runs = [read_run(d) for d in run_dirs]
    # Tests present in every run, in the first run's order.
    names = [t for t in runs[0][0] if all(t in r[0] for r in runs)]
    for d, (tests, _) in zip(run_dirs, runs):
        missing = [t for t in tests if t not in names]
        if missing:
            print(f"ensemble: warning: {', '.join(missing)} of {d} not in every run: left out", file=sys.stderr)
    if not names:
        fail("the runs have no test in common (compare runs of one study input).")
    n = len(runs)
    os.makedirs(out, exist_ok=True)
    labels = dict(QUANTITIES + [FABRIC_SPAN])

    stats = []  # (test, key, n, mean, se, min, max)
    for t in names:
        for key in labels:
            values = [r[0][t][key] for r in runs if key in r[0][t]]
            if len(values) == n:
                m, se = mean_se(values)
                stats.append((t, key, n, m, se, min(values), max(values)))
    with open(os.path.join(out, "ensemble.csv"), "w") as f:
        f.write(f"# Interlock direct shear ensemble of {n} runs: " + ", ".join(run_dirs) + "\n")
        f.write("# se = sample standard deviation / sqrt(n)\n")
        f.write("test,quantity,n,mean,se,min,max\n")
        for t, key, k, m, se, lo, hi in stats:
            f.write(f"{t},{key},{k},{m:.8g},{se:.8g},{lo:.8g},{hi:.8g}\n")

    # Pairs of tests at one sigma_n: the paired difference over runs.
    pairs = []  # (a, b, key, mean diff, se, t, runs a above b, runs b above a, sign test p, resolved)
    stress = {t: t.split("_")[-1] for t in names}
    for i, a in enumerate(names):  # a later test against each earlier one: "TG1 - unreinforced"
        for b in names[:i]:
            if stress[a] != stress[b]:
                continue
            for key in PAIRED:
                if not all(key in r[0][a] and key in r[0][b] for r in runs):
                    continue
                diffs = [r[0][a][key] - r[0][b][key] for r in runs]
                m, se = mean_se(diffs)
                # Identical differences (se 0) order the pair as surely as the sign test allows.
                t_stat = m / se if se > 0 else (math.copysign(math.inf, m) if m != 0 else float("nan"))
                up, down = sum(d > 0 for d in diffs), sum(d < 0 for d in diffs)
                p_sign = sign_test_p(up, down)
                resolved = not math.isnan(t_stat) and abs(t_stat) > t_quantile(n - 1) and p_sign < 0.05
                pairs.append((a, b, key, m, se, t_stat, up, down, p_sign, resolved))
    with open(os.path.join(out, "pairs.csv"), "w") as f:
        f.write(f"# paired differences a - b over {n} runs; resolved: |t| > {t_quantile(n - 1)} "
                f"(two-sided 95 %, {n - 1} degrees of freedom) and sign test p < 0.05\n")
        f.write("a,b,quantity,mean_difference,se,t,runs_a_above,runs_b_above,sign_test_p,resolved\n")
        for a, b, key, m, se, t_stat, up, down, p_sign, res in pairs:
            f.write(f"{a},{b},{key},{m:.8g},{se:.8g},{t_stat:.6g},{up},{down},{p_sign:.6g},{int(res)}\n")

    with open(os.path.join(out, "ensemble.md"), "w") as f:
        f.write(f"# Direct shear ensemble: {n} runs\n\n")
        f.write("Runs: " + ", ".join(f"`{d}`" for d in run_dirs) + "\n\n")
        f.write("Mean ± standard error (min–max) over the runs.\n\n")
        keys = [k for k in labels if any(s[1] == k for s in stats)]
        f.write("| test | " + " | ".join(labels[k] for k in keys) + " |\n")
        f.write("|---" * (len(keys) + 1) + "|\n")
        for t in names:
            cells = []
            for k in keys:
                s = next((s for s in stats if s[0] == t and s[1] == k), None)
                cells.append(f"{fmt(s[3])} ± {fmt(s[4])} ({fmt(s[5])}–{fmt(s[6])})" if s else "–")
            f.write(f"| {t} | " + " | ".join(cells) + " |\n")
        f.write(f"\nPaired differences a − b (the runs share each seed's lower layer and grains); "
                f"resolved where |t| > {t_quantile(n - 1):.3f} (Student's t, two-sided 95 %, "
                f"{n - 1} degrees of freedom) and the sign test's two-sided p < 0.05.\n\n")
        f.write("| a | b | quantity | a − b | t | runs a > b | runs b > a | sign test p | resolved |\n")
        f.write("|---|---|---|---|---|---|---|---|---|\n")
        for a, b, key, m, se, t_stat, up, down, p_sign, res in pairs:
            f.write(f"| {a} | {b} | {labels[key]} | {fmt(m)} ± {fmt(se)} | {t_stat:.2f} | {up} | {down} | "
                    f"{p_sign:.3g} | {'yes' if res else 'no'} |\n")

    style = {"unreinforced": "k", "BG1": "tab:blue", "BG2": "tab:orange", "TG1": "tab:red"}
    colour = {t: style.get(t.split("_")[0], "tab:green") for t in names}

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, key, label, scale in [(axes[0], "peak_tau_over_sigma_n", "peak τ/σ_n", 1),
                                  (axes[1], "max_dilation", "max dilation (%)", 100)]:
        for k, t in enumerate(names):
            values = [scale * r[0][t][key] for r in runs if key in r[0][t]]
            if not values:
                continue
            ax.plot([k] * len(values), values, "o", color=colour[t], alpha=0.4)
            m, se = mean_se(values)
            ax.errorbar([k + 0.2], [m], yerr=[se], fmt="s", color=colour[t], capsize=4)
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=20)
        ax.set_ylabel(label)
        ax.set_title(f"{label}: {n} runs (dots), mean ± s.e.")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "ensemble_peaks.png"), dpi=120)
    plt.close(fig)

    # Mean curves on the first run's strain grid (every run of one input records the same strains).
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for t in names:
        curves = [r[1].get(t) for r in runs]
        if any(c is None for c in curves):
            continue
        length = min(len(c) for c in curves)
        strain = [100 * row["shear_strain"] for row in curves[0][:length]]
        for ax, key in [(axes[0], "tau_over_sigma_n"), (axes[1], "normal_strain")]:
            scale = 100 if key == "normal_strain" else 1
            ms = [mean_se([scale * c[i][key] for c in curves]) for i in range(length)]
            mean = [m for m, _ in ms]
            se = [0 if math.isnan(s) else s for _, s in ms]
            ax.plot(strain, mean, color=colour[t], label=t)
            ax.fill_between(strain, [m - s for m, s in zip(mean, se)], [m + s for m, s in zip(mean, se)],
                            color=colour[t], alpha=0.2)
    axes[0].set_ylabel("τ/σ_n")
    axes[1].set_ylabel("normal strain (%), dilation positive")
    for ax in axes:
        ax.set_xlabel("shear strain (%)")
        ax.legend()
    axes[0].set_title(f"mean of {n} runs ± s.e.")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "ensemble_curves.png"), dpi=120)
    plt.close(fig)
    print(f"ensemble: {n} runs, {len(names)} tests: written to {out} "
          "(ensemble.md, ensemble.csv, pairs.csv, ensemble_peaks.png, ensemble_curves.png)")


if __name__ == "__main__":
    main()
