#!/usr/bin/env bash
# The geogrid tensile scenario as CI runs it: a short calibration converges to the target
# stiffness, writes the curve, the fitted Bond subsection (which parses as input) and the
# snapshots, and plots; bad input fails naming the entry, with FAILED.txt and no summary.
#   geogrid_tensile_runs.sh INTERLOCK_EXECUTABLE REPOSITORY_ROOT
set -u
exe=$1
root=$2
here=$(cd "$(dirname "$0")" && pwd)
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"
make_prm() { # OUT-DIR [sed expression] -> prm path
  sed -e "s|OUT|$work/$1|" ${2:+-e "$2"} "$here/tensile_short.prm" > "$work/$1.prm"
  echo "$work/$1.prm"
}

prm=$(make_prm ok)
check "--check accepts the tensile input" "$exe" --check "$prm"
"$exe" "$prm" > "$work/ok.log" 2>&1
rc=$?
check "short calibration exits 0" test $rc -eq 0
for f in summary.txt tensile.csv calibrated_bond.prm calibration.csv used_parameters.prm bonds.pvd particles.pvd; do
  check "short calibration wrote $f" test -s "$work/ok/$f"
done
check "no FAILED.txt after success" test ! -e "$work/ok/FAILED.txt"
check "calibration converged" grep -q "converged: stiffness" "$work/ok/summary.txt"
# 2.5 kN/m at 1 %, 5.0 at 2 %: the line through the origin is 250 kN/m. The calibration stops
# when the strip's least-squares stiffness is within 1 % of it (the last run line); each target
# point within 3 % (the short run's fast pull leaves a start-up transient of ~1-2 % at 1 %).
check "calibrated stiffness within 1 % of 250 kN/m" \
  awk '/^  run [0-9]+: initial stiffness/ { j = $5 + 0 } END { exit !(j > 247.5 && j < 252.5) }' "$work/ok/summary.txt"
check "calibrated strip within 3 % of both targets" awk -F, \
  '/^[0-9]/ { e = $4 < 0 ? -$4 : $4; if (e > 0.03) bad = 1; n++ } END { exit bad || n != 2 }' "$work/ok/calibration.csv"
# Before breakage every MD rib of a biaxial strip stretches like the strip: the largest rib
# strain equals the applied strain (3 %: at CI's fast pull the rib next to the moving clamp
# leads by ~2 %).
check "rib strain follows the strip strain" awk -F, \
  '/^[0-9]/ && $3 == 0 && $1 > 0.01 { r = $7 / $1; if (r < 0.97 || r > 1.03) bad = 1; n++ } END { exit bad || n < 5 }' \
  "$work/ok/tensile.csv"
check "quasi-static (kinetic/bond energy below 0.01)" \
  awk '/quasi-static check/ { r = $NF + 0; found = 1 } END { exit !(found && r < 0.01) }' "$work/ok/summary.txt"
sed -e "s|OUT|$work/again|" "$here/tensile_short.prm" | sed '/^subsection Bond$/,/^end$/d' > "$work/again.prm"
cat "$work/ok/calibrated_bond.prm" >> "$work/again.prm"
check "calibrated_bond.prm is valid input" "$exe" --check "$work/again.prm"
check "bond snapshot has the bond fields" grep -q "tensile_stress_ratio" "$work/ok/bonds_00000.vtu"
check "VTU and PVD files are well-formed XML" /usr/bin/python3 -c "
import glob, sys, xml.etree.ElementTree as ET
files = glob.glob('$work/ok/*.vtu') + glob.glob('$work/ok/*.pvd')
[ET.parse(f) for f in files]
sys.exit(0 if len(files) >= 6 else 1)"
if /usr/bin/python3 -c "import matplotlib" 2> /dev/null; then
  /usr/bin/python3 "$root/examples/geogrid_tensile/plot_tensile.py" "$work/ok" > /dev/null
  check "plot_tensile.py writes a PNG" bash -c "head -c 4 '$work/ok/tensile.png' | od -c | grep -q 'P   N   G'"
fi

# With a contact bond, the calibration first gives the parallel bond the strengths at which it
# breaks at the contact bond's separation (Tensile test/Parallel bond strength, default), and
# the fit keeps that: in calibrated_bond.prm sigma_c / k_n equals F_c / k_contact (1e-5, the
# file's 6 digits), in tension and in shear.
prm=$(make_prm split "s|set Contact bond normal stiffness = 0|set Contact bond normal stiffness = 2e5\n  set Contact bond \
normal strength = 50|; s|set Contact bond shear stiffness = 0|set Contact bond shear stiffness = 1e5\n  set Contact bond \
shear strength = 40|")
"$exe" "$prm" > "$work/split.log" 2>&1
check "calibration with a contact bond exits 0" test $? -eq 0
check "the summary says the parallel strengths were matched" \
  grep -q "parallel bond strength set for equal breaking separation" "$work/split/summary.txt"
check "calibrated parallel and contact bonds break at the same separation" awk -F' = ' '
  /Normal stiffness/ && !/Contact/ { kn = $2 } /Shear stiffness/ && !/Contact/ { ks = $2 }
  /Tensile strength/ { sn = $2 } /^  set Shear strength/ { ss = $2 }
  /Contact bond normal stiffness/ { cn = $2 } /Contact bond shear stiffness/ { cs = $2 }
  /Contact bond normal strength/ { fn = $2 } /Contact bond shear strength/ { fs = $2 }
  function off(a, b) { return a > b ? a / b - 1 : b / a - 1 }
  END { exit !(cn > 0 && cs > 0 && off(sn / kn, fn / cn) < 1e-5 && off(ss / ks, fs / cs) < 1e-5) }' \
  "$work/split/calibrated_bond.prm"

# Targets that bend over (250 kN/m secant at 1 %, 225 at 2 %): the calibration fits the
# hyperbola through them (K = 281.25 kN/m, printed 281.3; e_r = 0.08) and the bonds' softening strain with the
# stiffness; the strip then passes through both targets (3 %, as above) and the fitted Bond
# subsection carries the softening strain.
prm=$(make_prm soft "s|0.01:2.5, 0.02:5.0|0.01:2.5, 0.02:4.5|; s|set Calibration runs = 3|set Calibration runs = 5|")
"$exe" "$prm" > "$work/soft.log" 2>&1
check "calibration with softening exits 0" test $? -eq 0
check "softening calibration converged" grep -q "converged: stiffness, softening" "$work/soft/summary.txt"
check "softening target hyperbola K 281.3 kN/m, e_r 0.08" grep -q "K 281.3 kN/m, e_r 0.08," "$work/soft/summary.txt"
check "softening strip within 3 % of both targets" awk -F, \
  '/^[0-9]/ { e = $4 < 0 ? -$4 : $4; if (e > 0.03) bad = 1; n++ } END { exit bad || n != 2 }' "$work/soft/calibration.csv"
check "calibrated_bond.prm carries the softening strain" \
  awk -F' = ' '/Softening strain/ { e = $2 + 0 } END { exit !(e > 0.04 && e < 0.16) }' "$work/soft/calibrated_bond.prm"
check "the straight targets kept linear bonds" grep -q "set Softening strain = 0$" "$work/ok/calibrated_bond.prm"

prm=$(make_prm badcurve "s|0.01:2.5, 0.02:5.0|0.01-2.5|")
"$exe" "$prm" > "$work/badcurve.log" 2>&1
rc=$?
check "malformed target curve exits non-zero" test $rc -ne 0
check "malformed target curve names the entry" grep -q "Tensile test/Target curve" "$work/badcurve.log"

prm=$(make_prm badgrid "s|set Preset = BG1|set Preset = custom\n  set Rib width = 0|")
"$exe" "$prm" > "$work/badgrid.log" 2>&1
rc=$?
check "zero rib width exits non-zero" test $rc -ne 0
check "zero rib width names the entry" grep -q "Geogrid/Rib width" "$work/badgrid.log"

prm=$(make_prm tiny "s|set Width = 80|set Width = 10|")
"$exe" "$prm" > "$work/tiny.log" 2>&1
rc=$?
check "a strip without ribs exits non-zero" test $rc -ne 0
check "a strip without ribs leaves FAILED.txt and no summary" \
  bash -c "test -e '$work/tiny/FAILED.txt' && test ! -e '$work/tiny/summary.txt'"

finish "geogrid tensile"
