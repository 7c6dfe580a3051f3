#!/usr/bin/env bash
# Cost of a coupled run (issue 7): the coupled column of examples/coupled_column/ with 4000
# spheres (r = 5 mm, 31 DEM steps per FE step) for 30 ms without gravity (no settling), one thread.
#  1. The split: the exchange must cost <= 5 % of the DEM time.
#  2. The overhead (bench/coupled_overhead.cc): the coupled run must not cost more than 10 %
#     over DEM alone plus FE alone (the same FE domain). DEM alone three ways: the same lattice
#     in a rigid box; against the coupled run's triangles held still; and driven by the FE,
#     its triangles moved along the path they took in the coupled run (the same grains doing
#     the same work: the bound is checked against this one).
# Prints the times and two RESULT lines.
#   bench/coupled_split.sh   (BUILD_DIR=build; RADIUS=0.005 to change the grain size)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
if [[ ! -x $build/apps/interlock || ! -x $build/bench/coupled_overhead_bench ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target interlock coupled_overhead_bench -j2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e "s|set Sphere radius        = 0.01|set Sphere radius = ${RADIUS:-0.005}|" \
    -e "s|set Directory        = output/coupled_column|set Directory = $work/out|" \
    -e "s|set End time    = 0.06|set End time = 0.03|" \
    -e "s|set VTU interval     = 0.005|set VTU interval = 0|" \
    -e "s|set Gravity         = 9.81|set Gravity = 0|" \
    -e "s|set Settling time = 0.2|set Settling time = 0|" \
    "$root/examples/coupled_column/column.prm" > "$work/column.prm"
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "$build/apps/interlock" "$work/column.prm" | grep -E "spheres|N  |time:"
line=$(grep "time:" "$work/out/summary.txt")
dem=$(sed -E 's/.*DEM ([0-9.e+-]+) s.*/\1/' <<< "$line")
exchange=$(sed -E 's/.*exchange ([0-9.e+-]+) s.*/\1/' <<< "$line")
python3 -c "print(f'RESULT coupled exchange / DEM time = {$exchange / $dem * 100:.2f} % (target <= 5 %)')"
OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 "$build/bench/coupled_overhead_bench" \
  "$root/examples/coupled_column/column.prm" "${RADIUS:-0.005}" 0.03
