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
# XDMF + HDF5 (Output/XDMF = true): one .h5 per snapshot for both ranks, and a temporal
# collection in solution.xdmf; the last snapshot's displacement and total σ_zz at the sleeper
# centre (0, 0, 0) are the monitors' last row (HDF5 stores the fields in single precision).
for f in solution.xdmf solution_0000.h5 solution_0001.h5 solution_0002.h5; do
  check "wrote $f" test -s "$out/$f"
done
check "solution.xdmf: three snapshots at t = 0, 0.05, 0.1 s, each naming its .h5 and the fields" /usr/bin/python3 -c "
import sys, xml.etree.ElementTree as ET
grids = [g for g in ET.parse('$out/solution.xdmf').iter('Grid') if g.get('GridType') == 'Uniform']
times = [float(g.find('Time').get('Value')) for g in grids]
names = [{a.get('Name') for a in g.iter('Attribute')} for g in grids]
files = [{d.text.strip().split(':')[0] for d in g.iter('DataItem')} for g in grids]
need = {'displacement', 'velocity', 'stress_zz', 'strain_xy', 'material_id', 'mpi_rank'}
ok = times == [0.0, 0.05, 0.1] and all(need <= n for n in names)
ok = ok and files == [{'solution_000%d.h5' % k} for k in range(3)]
sys.exit(0 if ok else 1)"
check "HDF5 snapshot: both ranks' cells, and u_z, sigma_zz at the sleeper centre match monitors.csv" /usr/bin/python3 -c "
import csv, sys, h5py, numpy as np
f = h5py.File('$out/solution_0002.h5', 'r')
x, u, szz = f['nodes'][:], f['displacement'][:], f['stress_zz'][:, 0]
at = np.all(np.abs(x) < 1e-9, axis=1)
last = list(csv.DictReader(open('$out/monitors.csv')))[-1]
u_mm = -1e3 * u[at, 2]
s_kpa = 1e-3 * szz[at]
ok = at.sum() == 1 and set(np.unique(f['mpi_rank'][:, 0])) == {0.0, 1.0}
ok = ok and abs(u_mm[0] - float(last['sleeper_centre_settlement_mm'])) < 1e-6 * abs(u_mm[0])
ok = ok and abs(s_kpa[0] - float(last['sleeper_centre_sigma_zz_total_kPa'])) < 1e-6 * abs(s_kpa[0])
print('  u_z', u_mm, 'mm, sigma_zz', s_kpa, 'kPa; monitors', last['sleeper_centre_settlement_mm'], last['sleeper_centre_sigma_zz_total_kPa'])
sys.exit(0 if ok else 1)"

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
