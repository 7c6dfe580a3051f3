#!/usr/bin/env bash
# The track-foundation example as CI runs it: the shipped .prm passes --check; the short
# variant runs on 2 MPI ranks and writes what examples/track_foundation/README.md promises.
#   track_foundation_run.sh INTERLOCK_EXECUTABLE SHORT_PRM REPOSITORY_ROOT MPIEXEC
set -u
exe=$1
short=$2
root=$3
mpiexec=$4
export OPENBLAS_NUM_THREADS=${OPENBLAS_NUM_THREADS:-1} OMP_NUM_THREADS=${OMP_NUM_THREADS:-1}
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"

check "--check examples/track_foundation/track_foundation.prm" \
  bash -c "'$exe' --check '$root/examples/track_foundation/track_foundation.prm' | grep -q 'is valid (track foundation)'"

out=$work/out
sed -e "s|OUT|$out|" "$short" > "$work/input.prm"
"$mpiexec" -np 2 --allow-run-as-root --oversubscribe -x OPENBLAS_NUM_THREADS -x OMP_NUM_THREADS "$exe" "$work/input.prm" > "$work/log" 2>&1
rc=$?
cat "$work/log"
check "short run on 2 ranks exits 0" test $rc -eq 0
for f in used_parameters.prm summary.txt monitors.csv solution.pvd solution_0000.pvtu \
         solution_0000.0.vtu solution_0000.1.vtu solution_0002.pvtu; do
  check "wrote $f" test -s "$out/$f"
done
check "no monitors.csv.incomplete left" test ! -e "$out/monitors.csv.incomplete"
check "monitors.csv header names units" \
  grep -q '^time_s,load_kPa,sleeper_centre_settlement_mm,sleeper_centre_v_z_mm_s,sleeper_centre_sigma_zz_kPa,sleeper_centre_sigma_zz_total_kPa' "$out/monitors.csv"
check "monitors.csv has a row per step (t = 0 and 10 steps)" test "$(wc -l < "$out/monitors.csv")" -eq 12
check "pvd, pvtu and vtu are well-formed XML with the promised fields" python3 -c "
import glob, sys, xml.etree.ElementTree as ET
files = glob.glob('$out/*.vtu') + glob.glob('$out/*.pvtu') + glob.glob('$out/*.pvd')
[ET.parse(f) for f in files]
names = {a.get('Name') for a in ET.parse('$out/solution_0000.pvtu').iter() if a.get('Name')}
need = {'displacement', 'velocity', 'stress', 'strain', 'material_id', 'mpi_rank'}
sys.exit(0 if need <= names and len(glob.glob('$out/*.vtu')) == 6 else 1)"
# Physics sanity: under the sleeper the load settles the surface, more than the capping top
# below it; the haversine starts at 0, so the first row is at rest.
check "settlement under the sleeper positive and larger than at the capping top" python3 -c "
import csv, sys
rows = list(csv.DictReader(open('$out/monitors.csv')))
first, last = rows[0], rows[-1]
s0 = float(last['sleeper_centre_settlement_mm']); s1 = float(last['capping_top_settlement_mm'])
sys.exit(0 if float(first['sleeper_centre_settlement_mm']) == 0 and s0 > s1 > 0 else 1)"
check "summary printed" grep -q "Newmark steps" "$work/log"

finish "fem.track_foundation_example"
