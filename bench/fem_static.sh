#!/usr/bin/env bash
# interlock_fem static and Newmark solve times at ~30k, 100k and 300k dofs on 1 and 2 MPI
# ranks (bench/fem_static.cc says what is measured). A benchmark, never a test: run it on a
# quiet machine.
#
#   bench/fem_static.sh            (BUILD_DIR=build by default; builds fem_static_bench if needed)
#   SIZES="30k 100k" bench/fem_static.sh
#   REPEATS=5 bench/fem_static.sh  (fresh processes per configuration at 300k on 2 ranks; 3)
#
# Part 1: every size on 1 and 2 ranks, default AMG (six rigid-body modes), glibc's heap on
# transparent huge pages. Part 2, at 300k dofs on 2 ranks (the issue's reference point):
# REPEATS fresh processes of each of {huge pages, 4 KiB pages} × {six modes, translations},
# interleaved; the fastest and slowest total of each. Prints the RESULT lines at the end.
#
# Why the page size matters: on the VMs this project runs on, the first touch of a fresh
# 4 KiB page costs about 10 µs (a 1 GiB first touch takes 2.7 s, the second 0.03 s), and a
# 300k-dof run touches about 1.3 GB per rank. The bench (like `interlock`) re-executes itself
# with glibc's tunable glibc.malloc.hugetlb=1 (fem/huge_pages.h); INTERLOCK_HUGE_PAGES=0 is
# the 4 KiB-page run.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
sizes=${SIZES:-30k 100k 300k}
repeats=${REPEATS:-3}

if [[ ! -x $build/bench/fem_static_bench ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target fem_static_bench -j2
fi

# OpenBLAS (Debian's pthreads build) otherwise keeps a spinning helper thread per process.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1
log=$(mktemp)
trap 'rm -f "$log"' EXIT

# run RANKS HUGE TAG ARGS...: one fresh bench process (HUGE: 1 huge pages, 0 not); its RESULT
# lines get TAG appended.
run() {
  local ranks=$1 huge=$2 tag=$3
  shift 3
  INTERLOCK_HUGE_PAGES=$huge mpiexec -np "$ranks" --oversubscribe -x OPENBLAS_NUM_THREADS -x INTERLOCK_HUGE_PAGES \
    "$build/bench/fem_static_bench" "$@" | sed "/^RESULT/s/\$/ config=$tag/" | tee -a "$log" | grep -v '^RESULT'
}

echo "== Part 1: sizes $sizes, six rigid-body modes, huge pages"
for ranks in 1 2; do
  # shellcheck disable=SC2086
  run $ranks 1 table $sizes
done

if [[ " $sizes " == *" 300k "* ]]; then
  echo "== Part 2: 300k dofs on 2 ranks, $repeats fresh processes per configuration"
  for ((r = 1; r <= repeats; ++r)); do
    run 2 1 huge-6modes 300k > /dev/null
    run 2 0 4k-6modes 300k > /dev/null
    run 2 1 huge-translations 300k --translations-only > /dev/null
    run 2 0 4k-translations 300k --translations-only > /dev/null
  done
  grep '^RESULT size=300k ranks=2 .* config=[^t]' "$log" | awk '
    { for (i = 2; i <= NF; ++i) { split($i, kv, "="); v[kv[1]] = kv[2] }
      c = v["config"]; t = v["total_s"]
      if (!(c in lo) || t < lo[c]) lo[c] = t
      if (!(c in hi) || t > hi[c]) hi[c] = t
      it[c] = v["cg_it"]; n[c]++; nm[c] = nm[c] " " v["newmark_us_per_dof"] }
    END { for (c in lo)
            printf "300k, 2 ranks, %-18s static total %.2f-%.2f s (%d runs, %d CG it); Newmark us/dof:%s\n",
                   c, lo[c], hi[c], n[c], it[c], nm[c] }' | sort
  echo "(reference, a plain deal.II 9.4 + ML program on this machine kind: 304k dofs, 2 ranks, 3.9-4.4 s; 1 rank 6.7-7.3 s)"
fi
grep '^RESULT' "$log"
