#!/usr/bin/env bash
# examples/direct_shear/ensemble.py on six hand-made runs (and three of them) whose statistics
# are worked out by hand below, and its bad-input paths. Usage: ensemble_runs.sh SOURCE_DIR
set -uo pipefail
root=$1
source "$root/tests/check_helpers.sh"
script=$root/examples/direct_shear/ensemble.py
if ! /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then
  echo "python3-matplotlib missing (scripts/install-deps installs it)"; exit 1
fi

# Six runs of two tests, run k taking the values of k mod 3. Peaks: control 1.0, 1.2, 1.4
# (mean 1.2, s = sqrt(0.16 / 5) = 0.178885, s.e. s / sqrt(6) = 0.0730297); TG1 1.5, 1.6, 1.8
# (mean 1.63333). Paired TG1 - control: 0.5, 0.4, 0.4, mean 0.433333, s = 0.0516398, s.e.
# 0.0210819, t = 20.555 > 2.571 (5 degrees of freedom), 6 of 6 runs one way: sign test p =
# 2 / 64 = 0.03125 < 0.05, resolved. Dilation control 0.03, 0.02, 0.04, TG1 0.025, 0.03, 0.035:
# differences -0.005, 0.01, -0.005, mean 0, TG1 above in 2 runs and below in 4 (p 0.6875).
# F_zz over the series: control 0.40 and 0.35 + 0.01 (k mod 3) (span 0.05, 0.04, 0.03), TG1
# 0.36 and 0.34.
peaks_c=(1.0 1.2 1.4); peaks_t=(1.5 1.6 1.8); dil_c=(0.03 0.02 0.04); dil_t=(0.025 0.03 0.035)
header="test,geogrid,sigma_n_kPa,peak_tau_over_sigma_n,strain_at_peak,residual_tau_over_sigma_n,max_dilation,efficiency_alpha"
runs=()
for k in 0 1 2 3 4 5; do
  d=$work/run$k; m=$((k % 3)); runs+=("$d")
  mkdir -p "$d/unreinforced_6.7kPa" "$d/TG1_6.7kPa"
  { echo "$header"
    echo "unreinforced_6.7kPa,none,6.7,${peaks_c[m]},0.03,1.0,${dil_c[m]},1"
    echo "TG1_6.7kPa,TG1,6.7,${peaks_t[m]},0.04,1.1,${dil_t[m]},1.3"; } > "$d/summary.csv"
  for t in unreinforced_6.7kPa TG1_6.7kPa; do
    if [[ $t == TG1* ]]; then low=0.34; high=0.36; else low=$(awk -v m=$m 'BEGIN{print 0.35 + 0.01 * m}'); high=0.40; fi
    { echo "# a comment line"
      echo "shear_strain,tau_over_sigma_n,normal_strain,F_zz"
      echo "0,0,0,$high"; echo "0.05,1.2,0.01,$low"; echo "0.1,1.0,0.02,$high"; } > "$d/$t/series.csv"
  done
done

out=$work/ens
/usr/bin/python3 "$script" "$out" "${runs[@]}" > "$work/ens.log" 2>&1
check "six runs: exit 0" test $? -eq 0
value() { # FILE MATCH FIELDS: the fields (cut -f) of the first line starting with "MATCH,"
  grep "^$2," "$1" | head -n1 | cut -d, -f"$3"
}
near() { # A B TOL
  awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN{exit !(a != "" && (a - b) ^ 2 <= t * t)}'
}
csv=$out/ensemble.csv
check "control peak mean 1.2" near "$(value "$csv" unreinforced_6.7kPa,peak_tau_over_sigma_n 4)" 1.2 1e-9
check "control peak s.e. 0.0730297" near "$(value "$csv" unreinforced_6.7kPa,peak_tau_over_sigma_n 5)" 0.0730297 1e-7
check "TG1 peak: n 6, min 1.5, max 1.8" test "$(value "$csv" TG1_6.7kPa,peak_tau_over_sigma_n 3,6,7)" == 6,1.5,1.8
check "TG1 peak mean 1.63333 (8 digits in the file)" near "$(value "$csv" TG1_6.7kPa,peak_tau_over_sigma_n 4)" 1.633333333 1e-7
check "control F_zz span mean 0.04" near "$(value "$csv" unreinforced_6.7kPa,fabric_span_F_zz 4)" 0.04 1e-9
pairs=$out/pairs.csv
key=TG1_6.7kPa,unreinforced_6.7kPa,peak_tau_over_sigma_n
check "paired peak difference 0.433333" near "$(value "$pairs" $key 4)" 0.433333333 1e-7
check "its s.e. 0.0210819" near "$(value "$pairs" $key 5)" 0.0210819 1e-7
check "its t = 20.555" near "$(value "$pairs" $key 6)" 20.555 2e-3
check "sign test p 0.03125" near "$(value "$pairs" $key 9)" 0.03125 1e-9
check "TG1 above in 6 of 6 runs: resolved" test "$(value "$pairs" $key 7,8,10)" == "6,0,1"
key=TG1_6.7kPa,unreinforced_6.7kPa,max_dilation
check "paired dilation difference 0" awk -F, "/^$key,/{found = 1; ok = \$4 ^ 2 < 1e-18} END{exit !(found && ok)}" "$pairs"
check "dilation: 2 runs above, 4 below, p 0.6875, not resolved" test "$(value "$pairs" $key 7-10)" == "2,4,0.6875,0"
check "ensemble.md has both tables" bash -c "grep -q 'Paired differences' '$out/ensemble.md' && grep -q '^| TG1_6.7kPa |' '$out/ensemble.md'"
for f in ensemble_peaks ensemble_curves; do
  check "$f.png written" bash -c "head -c 4 '$out/$f.png' | od -c | grep -q 'P   N   G'"
done
# Three of the runs: t = 13.0 clears its quantile (4.303), but 3 of 3 has sign test p 0.25, so
# the order is not called resolved on a t that a single outlier could make.
/usr/bin/python3 "$script" "$work/ens3" "${runs[@]:0:3}" > "$work/ens3.log" 2>&1
key=TG1_6.7kPa,unreinforced_6.7kPa,peak_tau_over_sigma_n
check "three runs: t 13.0, p 0.25, not resolved" bash -c "
  [[ \$(grep '^$key,' '$work/ens3/pairs.csv' | cut -d, -f7-10) == 3,0,0.25,0 ]] &&
  awk -F, '/^$key,/{exit !((\$6 - 13) ^ 2 < 1e-6)}' '$work/ens3/pairs.csv'"

# Bad input: one run only, a run without summary.csv, a run given twice.
/usr/bin/python3 "$script" "$work/bad1" "$work/run0" > "$work/bad1.log" 2>&1
refused "one run: usage" $? "RUN_DIRECTORY" "$work/bad1.log" "$work/bad1/ensemble.csv"
mkdir -p "$work/empty"
/usr/bin/python3 "$script" "$work/bad2" "$work/run0" "$work/empty" > "$work/bad2.log" 2>&1
refused "run without summary.csv" $? "$work/empty/summary.csv not found" "$work/bad2.log" "$work/bad2/ensemble.csv"
/usr/bin/python3 "$script" "$work/bad3" "$work/run0" "$work/run0/" > "$work/bad3.log" 2>&1
refused "a run given twice" $? "given twice" "$work/bad3.log" "$work/bad3/ensemble.csv"
finish "ensemble"
