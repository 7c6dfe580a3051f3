#!/usr/bin/env bash
# The examples as CI runs them: every shipped .prm passes --check; a short pour runs and writes
# what the README promises (series.csv with unit-named columns, PVD series of well-formed VTU,
# used_parameters.prm, summary.txt) and reports a closed energy balance.
#   example_runs.sh INTERLOCK_EXECUTABLE REPOSITORY_ROOT
set -u
exe=$1
root=$2
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"

for prm in "$root"/examples/*/*.prm "$root"/bench/*.prm; do
  check "--check $(basename "$prm")" "$exe" --check "$prm"
done
# The executable backs its heap with transparent huge pages unless told not to (fem/huge_pages.h).
if grep -q '\[never\]' /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null; then
  check "--version: 4 KiB pages where the kernel has no huge pages" bash -c "'$exe' --version | grep -q 'heap *4 KiB pages'"
else
  check "--version: heap on transparent huge pages" bash -c "'$exe' --version | grep -q 'heap *transparent huge pages'"
fi
check "--version: INTERLOCK_HUGE_PAGES=0 keeps 4 KiB pages" \
  bash -c "INTERLOCK_HUGE_PAGES=0 '$exe' --version | grep -q 'heap *4 KiB pages (INTERLOCK_HUGE_PAGES=0)'"
check "--print-parameters lists Time step" bash -c "'$exe' --print-parameters | grep -q 'set Time step'"

here=$(cd "$(dirname "$0")" && pwd)
sed -e "s|OUT|$work/pour|" "$here/pour_short.prm" > "$work/pour.prm"
"$exe" "$work/pour.prm" > "$work/log" 2>&1
rc=$?
check "short pour exits 0" test $rc -eq 0
for f in series.csv particles.pvd walls.pvd used_parameters.prm summary.txt particles_00003.vtu spheres.csv; do
  check "short pour wrote $f" test -s "$work/pour/$f"
done
check "series.csv header names units" grep -q '^time_s,step,kinetic_J' "$work/pour/series.csv"
# The final packing, one row per sphere of the summary, as a Particles/Source = csv reads it.
check "spheres.csv holds every sphere" python3 -c "
import csv, re, sys
rows = list(csv.DictReader(l for l in open('$work/pour/spheres.csv') if not l.startswith('#')))
n = int(re.search(r'spheres +(\d+)', open('$work/pour/summary.txt').read()).group(1))
sys.exit(0 if len(rows) == n and all(float(r['radius']) > 0 for r in rows) else 1)"
check "VTU files are well-formed XML" python3 -c "
import glob, sys, xml.etree.ElementTree as ET
files = glob.glob('$work/pour/*.vtu') + glob.glob('$work/pour/*.pvd')
[ET.parse(f) for f in files]
sys.exit(0 if len(files) >= 8 else 1)"
# The balance line reads 'energy balance error    X % of energy moved'; demand below 1 %.
check "short pour closes its energy balance within 1 %" awk '/energy balance error/ { exit !($4 < 1.0) }' "$work/log"
check "progress or summary printed" grep -q "ns per particle-step" "$work/log"

finish "app.examples"
