#!/usr/bin/env bash
# Bond speed (issue: a bond must not cost more than 2x a sphere-sphere contact): ns per
# bond-step on a 300 x 300 mm TG1 sheet against ns per contact-step on a lattice of the same
# size, one thread, each a difference of two runs (see bond_cost.cc). Ends with a RESULT line.
#   bench/bond_cost.sh   (BUILD_DIR=build; STEPS, REPEATS to change)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
if [[ ! -x $build/bench/bond_cost_bench ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target bond_cost_bench -j2
fi
OMP_NUM_THREADS=1 OMP_PROC_BIND=true "$build/bench/bond_cost_bench" "${STEPS:-20000}" "${REPEATS:-3}"
