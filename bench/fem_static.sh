#!/usr/bin/env bash
# interlock_fem static and Newmark solve times at ~30k, 100k and 300k dofs on 1 and 2 MPI
# ranks (bench/fem_static.cc says what is measured). A benchmark, never a test: run it on a
# quiet machine.
#
#   bench/fem_static.sh            (BUILD_DIR=build by default; builds fem_static_bench if needed)
#   SIZES="30k 100k" bench/fem_static.sh
#
# Prints the per-size lines of both rank counts, then the RESULT lines.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
sizes=${SIZES:-30k 100k 300k}

if [[ ! -x $build/bench/fem_static_bench ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target fem_static_bench -j2
fi

# OpenBLAS (Debian's pthreads build) otherwise keeps a spinning helper thread per process.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for ranks in 1 2; do
  # shellcheck disable=SC2086
  mpiexec -np $ranks --oversubscribe -x OPENBLAS_NUM_THREADS "$build/bench/fem_static_bench" $sizes | tee -a "$log" | grep -v '^RESULT'
done
grep '^RESULT' "$log"
