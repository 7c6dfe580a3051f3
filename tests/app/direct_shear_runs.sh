#!/usr/bin/env bash
# The direct shear scenario as CI runs it: the quick example (an unreinforced and a TG1
# specimen of the same grains on one levelled lower layer, the grid laid on it and clamped
# outside the box, both compacted to the same porosity, sheared at 6.7 kPa)
# runs; consolidation ends with the platen at rest; the servo holds sigma_n within 2 % while
# shearing; tau from the upper and lower halves agree within 5 %; the unreinforced dense
# specimen shows a peak and dilation; TG1 gives the higher peak tau/sigma_n, and its grid keeps
# most of its parallel bonds; outputs and plots exist and parse. Bad input (sigma_n <= 0, a
# shear speed with I > 0.1, a consolidation that cannot settle in the time allowed, a specimen
# from another box, a geogrid that does not fit) fails
# naming the entry and leaves nothing that looks finished.
#   direct_shear_runs.sh INTERLOCK_EXECUTABLE REPOSITORY_ROOT
set -u
exe=$1
root=$2
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"
make_prm() { # NAME [sed expression] -> prm path: the quick example writing into $work/NAME
  sed -e "s|output/direct_shear_quick|$work/$1|" -e "s|\.\./\.\./data|$root/data|g" ${2:+-e "$2"} \
    "$root/examples/direct_shear/quick.prm" > "$work/$1.prm"
  echo "$work/$1.prm"
}

prm=$(make_prm quick)
check "--check accepts the quick example" "$exe" --check "$prm"
"$exe" "$prm" > "$work/quick.log" 2>&1
rc=$?
check "quick example exits 0" test $rc -eq 0
[[ $rc -eq 0 ]] || tail -20 "$work/quick.log"
out=$work/quick
for f in summary.csv summary.md used_parameters.prm specimen_unreinforced/specimen.h5 specimen_unreinforced/summary.txt \
  specimen_TG1/specimen.h5 specimen_TG1/summary.txt; do
  check "quick example wrote $f" test -s "$out/$f"
done
for t in unreinforced_6.7kPa TG1_6.7kPa; do
  for f in series.csv profiles.csv consolidation.csv summary.txt particles.pvd walls.pvd contacts.pvd; do
    check "$t wrote $f" test -s "$out/$t/$f"
  done
done
check "TG1 wrote its bonds" test -s "$out/TG1_6.7kPa/bonds.pvd"
# Consolidation ends at rest: the platen, still settling under sigma_n, creeps slower than
# Consolidation creep (default 0.01) x the shear speed (50 mm/s) in the last 2-ms block. Before
# this criterion shearing began with the platen still moving down at ~30 mm/s (coordination 3.3
# where the specimen at rest has 4.5).
for t in unreinforced_6.7kPa TG1_6.7kPa; do
  check "$t: consolidation.csv ends with the platen slower than 0.5 mm/s at sigma_n within 2 %" /usr/bin/python3 -c "
import csv, sys
rows = list(csv.DictReader(l for l in open('$out/$t/consolidation.csv') if not l.startswith('#')))
last = rows[-1]
ok = len(rows) >= 5 and abs(float(last['platen_speed_mm_s'])) < 0.5 and abs(float(last['sigma_n_platen_kPa']) / 6.7 - 1) < 0.02
sys.exit(0 if ok else 1)"
done
check "no FAILED.txt after success" test ! -e "$out/FAILED.txt"
# Both specimens compacted to Specimen/Target porosity 0.235: within the 0.005 the platen may
# overshoot it (the grid's spheres count as solid). Consolidation at 6.7 kPa then compacts them
# further, by different amounts (summary.csv's porosity column, e.g. 0.208 and 0.223).
check "both specimens prepared within 0.005 of porosity 0.235" awk \
  '$1 == "porosity" { n++; if ($2 > 0.235 + 1e-4 || $2 < 0.230) bad = 1 } END { exit bad || n != 2 }' \
  "$out/specimen_unreinforced/summary.txt" "$out/specimen_TG1/summary.txt"
# summary.csv columns: 1 test, 4 peak, 6 residual, 7 max dilation, 12 servo error (the largest
# record's), 13 tau upper/lower mismatch.
# The servo holds sigma_n within 2 % while shearing: every record (0.5 mm of shear, its mean
# over every step, the load cell's reading) after 0.5 % strain. Measured 2026-12-24: 0.63 %
# (unreinforced) and 0.72 % (TG1). Before the servo left the dashpots out of its gain (that
# day) an unreinforced quick-tier specimen's records strayed by up to 9.7 %.
check "servo holds sigma_n within 2 % in every record after 0.5 % strain" awk -F, \
  'NR > 1 { if ($12 >= 0.02) bad = 1; n++ } END { exit bad || n != 2 }' "$out/summary.csv"
check "tau from the upper and lower halves agree within 5 %" awk -F, \
  'NR > 1 { if ($13 >= 0.05) bad = 1; n++ } END { exit bad || n != 2 }' "$out/summary.csv"
check "unreinforced: a peak (10 % above the residual) and dilation" awk -F, \
  '$1 == "unreinforced_6.7kPa" { ok = ($4 > 1.1 * $6 && $7 > 0.005) } END { exit !ok }' "$out/summary.csv"
# The seed's finding for TG1 against unreinforced: the higher peak tau/sigma_n. Both specimens
# are compacted to the same porosity (0.235) on the same levelled lower layer, as the lab
# prepares both to one unit weight. Seed 1, time step 3.5e-6 s, measured 2026-12-22 with the
# bond law calibrated at equal breaking separation: TG1 peak 2.274 against 1.386 (alpha 1.64).
# One realisation: single quick-tier peaks scatter by 15-25 % (docs/direct_shear.md, "What is
# missing"); the margin here is 64 %.
# The seed's other finding, TG1 dilating less, is printed but no longer asserted: with the grid
# keeping its bending stiffness TG1 dilates more (3.47 against 2.82 %; the default tier's TG1
# too: 3.70 against 3.34 %). It held, by 0.5 %, only while the grid's parallel bonds broke.
awk -F, '$1 ~ /_6.7kPa$/ { printf "  %s: peak tau/sigma_n %.3f, max dilation %.2f %%\n", $1, $4, 100 * $7 }' "$out/summary.csv"
check "TG1 peak tau/sigma_n above the unreinforced one" awk -F, \
  '$1 == "unreinforced_6.7kPa" { u = $4 } $1 == "TG1_6.7kPa" { t = $4 } END { exit !(u > 0 && t > u) }' "$out/summary.csv"
# The grid keeps its bending stiffness: with the parallel bond breaking at the contact bond's
# separation (Tensile test/Parallel bond strength, docs/geogrids.md) 274 of TG1's 1584 bonds
# (17 %) lose the parallel part by 10 % strain; with the strengths in Table 1's ratio 1172
# (74 %) did, and the ribs shear as hinges. The bound, 30 %, lies between.
check "TG1: fewer than 30 % of the grid's bonds lose the parallel part" /usr/bin/python3 -c "
import csv, re, sys
rows = list(csv.DictReader(l for l in open('$out/TG1_6.7kPa/series.csv') if not l.startswith('#')))
last = rows[-1]
total = int(re.search(r'of (\d+) bonds broken', open('$out/TG1_6.7kPa/summary.txt').read()).group(1))
n = int(last['parallel_broken_bonds']) + int(last['broken_bonds'])
print('  TG1: %d of %d bonds with the parallel part broken at %.1f %% strain' % (n, total, 100 * float(last['shear_strain'])))
sys.exit(0 if total > 1000 and n < 0.30 * total else 1)"
# (trace to 1e-6: the file carries 8 significant digits)
check "series.csv parses: 31 rows, strain 0 to 10 %, fabric trace 1" /usr/bin/python3 -c "
import csv, sys
rows = list(csv.DictReader(l for l in open('$out/unreinforced_6.7kPa/series.csv') if not l.startswith('#')))
f = [float(r['F_xx']) + float(r['F_yy']) + float(r['F_zz']) for r in rows[1:]]
ok = len(rows) == 31 and float(rows[0]['shear_strain']) == 0 and abs(float(rows[-1]['shear_strain']) - 0.1) < 1e-6
sys.exit(0 if ok and all(abs(x - 1) < 1e-6 for x in f) else 1)"
check "VTU and PVD files are well-formed XML" /usr/bin/python3 -c "
import glob, sys, xml.etree.ElementTree as ET
files = glob.glob('$out/*/*.vtu') + glob.glob('$out/*/*.pvd')
[ET.parse(f) for f in files]
sys.exit(0 if len(files) >= 20 else 1)"
if /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then
  /usr/bin/python3 "$root/examples/direct_shear/plot_direct_shear.py" "$out" > /dev/null
  for f in fig5a_stress_ratio fig5b_normal_strain fig6_force_profile fig7_fabric geogrid_bonds; do
    check "plot $f.png written" bash -c "head -c 4 '$out/$f.png' | od -c | grep -q 'P   N   G'"
  done
fi

specimen="set Specimen file = $out/specimen_unreinforced/specimen.h5"
bad() { # NAME EXPECTED-TEXT SED-EXPRESSION
  local p
  p=$(make_prm "$1" "$3")
  "$exe" "$p" > "$work/$1.log" 2>&1
  local rc=$?
  check "$1: exits non-zero" test $rc -ne 0
  # (deal.II wraps long messages: compare with the line breaks and indentation folded)
  check "$1: message names '$2'" bash -c "tr -s ' \n' '  ' < '$work/$1.log' | grep -q '$2'"
  check "$1: no summary written" test ! -e "$work/$1/summary.csv"
}
# A servo that cannot hold sigma_n is reported, not hidden: proportional only (Servo integral
# time 0) at a twentieth of the default gain it lags a specimen dilating at v by v / G (the
# closed form, Servo.IntegralTermRemovesTheLagBehindAMovingSpecimen), ~1.9 kPa at 20 mm/s on
# the quick platen, far above 2 % of 6.7 kPa. The run completes (the test is sheared, its
# figures are against the measured platen stress) and warns, in the log, summary.txt and
# summary.md. To 3 % strain, unreinforced, from the saved specimen.
p=$(make_prm lagging "s|  set Shear speed           = 50|  set Shear speed           = 50\n  $specimen\n  set Servo gain = 0.025\n  set Servo integral time = 0\n  set Maximum shear strain = 0.03|")
sed -i -e "s|^  set Configurations        = none, TG1|  set Configurations        = none|" \
  -e "s|^  set Maximum shear strain  = 0.1||" "$p"
"$exe" "$p" > "$work/lagging.log" 2>&1
rc=$?
check "lagging servo: the run completes" test $rc -eq 0
[[ $rc -eq 0 ]] || tail -20 "$work/lagging.log"
check "lagging servo: the log warns that sigma_n strayed" grep -q "warning: a record's platen stress strayed" \
  "$work/lagging.log"
check "lagging servo: summary.txt warns and summary.md marks the servo error" bash -c \
  "grep -q 'strayed' '$work/lagging/unreinforced_6.7kPa/summary.txt' && grep -q '% ⚠ | [0-9.]* % | [0-9.]* %' '$work/lagging/summary.md'"

bad sigma "Direct shear/Normal stresses" "s|  set Normal stresses       = 6.7|  set Normal stresses       = 0|"
bad fast "Maximum inertial number" "s|  set Shear speed           = 50|  set Shear speed           = 5000\n  $specimen|"
check "fast: FAILED.txt says why" grep -q "inertial number" "$work/fast/FAILED.txt"
bad unsettled "Direct shear/Maximum consolidation time" "s|  set Shear speed           = 50|  set Shear speed           = 50\n  set Maximum consolidation time = 0.05\n  $specimen|"
bad otherbox "was prepared in a box" "s|  set Box size              = 150, 150, 100|  set Box size              = 200, 200, 100\n  $specimen|"
bad biggrid "does not fit the shear box" "s|  set Box size              = 150, 150, 100|  set Box size              = 30, 30, 100\n  $specimen|"
finish "direct shear runs"
