#!/usr/bin/env bash
# The specimen scenario as CI runs it: a short preparation writes the saved state, the VTU
# files, the generated grading and a summary with porosity and unit weight; bad input (a
# missing template file, an impossible unit weight, a layer above the box, a compaction friction
# that is not a number, a time step above the clumps' critical step, a generation region too
# low for the grains) fails with a message naming the entry,
# a non-zero exit, FAILED.txt and no summary.
#   specimen_runs.sh INTERLOCK_EXECUTABLE REPOSITORY_ROOT
set -u
exe=$1
root=$2
here=$(cd "$(dirname "$0")" && pwd)
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"
make_prm() { # OUT-DIR [sed expression] -> prm path
  sed -e "s|OUT|$work/$1|" -e "s|ROOT|$root|g" ${2:+-e "$2"} "$here/specimen_short.prm" > "$work/$1.prm"
  echo "$work/$1.prm"
}

prm=$(make_prm ok)
check "--check accepts the specimen input" "$exe" --check "$prm"
"$exe" "$prm" > "$work/ok.log" 2>&1
rc=$?
check "short specimen exits 0" test $rc -eq 0
for f in summary.txt specimen.h5 particles.vtu walls.vtu grading.csv used_parameters.prm; do
  check "short specimen wrote $f" test -s "$work/ok/$f"
done
check "no FAILED.txt after success" test ! -e "$work/ok/FAILED.txt"
check "count and cost printed before generating" grep -q "grains" "$work/ok.log"
check "summary reports porosity and unit weight" grep -q "porosity .*dry unit weight .* kN/m^3" "$work/ok/summary.txt"
check "summary compares the grading" grep -q "D50" "$work/ok/summary.txt"
check "saved state is HDF5" bash -c "head -c 8 '$work/ok/specimen.h5' | od -c | grep -q 'H   D   F'"
check "porosity is a physical number (0.2-0.8)" awk '/^porosity/ { p = $2 + 0; exit !(p > 0.2 && p < 0.8) }' "$work/ok/summary.txt"

prm=$(make_prm missing "s|basalt_typical_a_s08.csv|no_such_template.csv|")
"$exe" "$prm" > "$work/missing.log" 2>&1
rc=$?
check "missing template file exits non-zero" test $rc -ne 0
check "missing template file is named" grep -q "no_such_template.csv" "$work/missing.log"
check "missing template leaves FAILED.txt, no summary" bash -c "test -e '$work/missing/FAILED.txt' && test ! -e '$work/missing/summary.txt'"

prm=$(make_prm dense "/subsection Specimen/,/^end\$/ s|^end\$|  set Target dry unit weight = 19\nend|")
"$exe" "$prm" > "$work/dense.log" 2>&1
rc=$?
check "impossible unit weight exits non-zero" test $rc -ne 0
check "impossible unit weight names the entry" grep -q "Specimen/Target dry unit weight" "$work/dense.log"

# In two layers: the summary says where the lower layer was levelled and tamped to.
prm=$(make_prm layers "/subsection Specimen/,/^end\$/ s|^end\$|  set Layer height = 0.02\nend|")
"$exe" "$prm" > "$work/layers.log" 2>&1
rc=$?
check "two-layer specimen exits 0" test $rc -eq 0
check "two-layer summary reports the level" grep -q "in two layers: the lower one levelled at 20.0 mm" "$work/layers/summary.txt"

prm=$(make_prm highlayer "/subsection Specimen/,/^end\$/ s|^end\$|  set Layer height = 0.05\nend|")
"$exe" "$prm" > "$work/highlayer.log" 2>&1
refused "layer above the box" $? "Specimen/Layer height" "$work/highlayer.log" "$work/highlayer/summary.txt"

prm=$(make_prm badfriction "/subsection Specimen/,/^end\$/ s|^end\$|  set Compaction friction = low\nend|")
"$exe" "$prm" > "$work/badfriction.log" 2>&1
refused "compaction friction that is not a number" $? "Specimen/Compaction friction = 'low' is invalid" \
  "$work/badfriction.log" "$work/badfriction/summary.txt"

# Refused before any grain is generated: a time step above the safety x the clumps' own critical
# step (the rotation or translation of the smallest grain as a clump), and a generation region
# the grains' bounding spheres would fill beyond random placement's jamming limit.
prm=$(make_prm longstep)
"$exe" "$prm" --set "Simulation/Time step=1e-3" > "$work/longstep.log" 2>&1
refused "time step above the clumps' critical step" $? "of the smallest grain as a clump of" \
  "$work/longstep.log" "$work/longstep/summary.txt" "$work/longstep/specimen.h5"
check "  refused before generating" bash -c "! grep -q 'generating' '$work/longstep.log'"
prm=$(make_prm lowregion)
"$exe" "$prm" --set "Specimen/Generation height=0.002" > "$work/lowregion.log" 2>&1
refused "generation region too low" $? "random placement jams. Set Specimen/Generation height to" \
  "$work/lowregion.log" "$work/lowregion/summary.txt" "$work/lowregion/specimen.h5"

finish "app.specimen"
