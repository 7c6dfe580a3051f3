#!/usr/bin/env bash
# Clump speed: a dense settled pack of N_GRAINS (default 10,648) rigid clumps of the shipped
# 8-sphere template basalt_typical_a (d_eq 6 mm) in a closed box, linear springs of the peer
# workload; Interlock on 1 and 2 threads, against the same number of free spheres settled the
# same way into columns with about as few contacts per sphere (the clump overhead), and — when
# `yade` is installed — YADE on the same settled clump pack, one thread, in this one invocation.
# With DENSE=1 also a random dense pack of free spheres (eight times the contacts per sphere;
# its settling alone takes about ten minutes). Figures are ns per sphere-step (and per
# clump-step). Each pack is settled once (SETTLE steps with dashpots under tenfold gravity, a
# quarter as many at g, still damped; see clump_pack.cc), then timed at the workload's law over
# TIMED steps on 1 thread and on 2, with the full fixed Verlet skin and with the adaptive one.
# The clump overhead is given two ways: against the free spheres in columns, and at the same
# spheres, pairs and contacts, from the clump stage's share of the clump pack's own time loop
# (Simulation::stage_times(): free, the same spheres would skip that stage; they would add their
# own kick and drift, which members skip, so the figure is an upper bound).
#
#   bench/clump_pack.sh        (BUILD_DIR=build; N_GRAINS, SETTLE, TIMED, YADE_STEPS, DENSE,
#                               STATE_DIR to keep the settled packs there and reuse them in
#                               later invocations)
#
# Ends with one machine-readable RESULT line.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
n=${N_GRAINS:-10648}
settle=${SETTLE:-80000}
timed=${TIMED:-2000}
yade_steps=${YADE_STEPS:-200}

if [[ ! -x $build/bench/clump_pack_bench ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target clump_pack_bench -j2
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

field() { sed -n "s/.* $1 \([0-9.e+-]*\).*/\1/p"; }
run() { # mode [yade file] -> one bench line per thread count, 1 and 2
  local state=()
  if [[ -n ${STATE_DIR:-} ]]; then state=(STATE="$STATE_DIR/$1_${n}_$settle.h5"); fi
  env "${state[@]}" OMP_NUM_THREADS=2 OMP_PROC_BIND=true "$build/bench/clump_pack_bench" "$1" "$n" "$settle" "$timed" ${2:-}
}
line() { grep " skin_mode $1 threads $2 "; } # skin mode, threads

echo "clumps: settling, then 1 and 2 threads, fixed and adaptive skin ..." >&2; c=$(run clumps "$work/pack.csv"); echo "$c"
echo "free spheres in columns: settling, then 1 and 2 threads, both skins ..." >&2; s=$(run lattice); echo "$s"
if [[ ${DENSE:-0} == 1 ]]; then
  echo "free spheres, random dense pack: settling, then 1 and 2 threads, both skins ..." >&2; run spheres
fi
ns() { echo "$1" | line "$2" "$3" | field ns_per_sphere_step; } # output, skin mode, threads
same() { echo "$1" | line "$2" 1 | field overhead_same_contacts; } # clump output, skin mode
yade_ns=nan
if command -v yade > /dev/null 2>&1; then
  echo "yade, 1 thread, same pack ..." >&2
  y=$(yade -j1 -n -x "$root/bench/clump_pack_yade.py" "$work/pack.csv" "$yade_steps" 2>/dev/null | grep "^yade spheres")
  echo "$y"
  yade_ns=$(echo "$y" | field ns_per_sphere_step)
fi
for mode in fixed adaptive; do
  awk -v m=$mode -v c1="$(ns "$c" $mode 1)" -v c2="$(ns "$c" $mode 2)" -v s1="$(ns "$s" $mode 1)" -v y="$yade_ns" \
      -v o="$(same "$c" $mode)" 'BEGIN {
    printf "%s skin: clump overhead (clump pack vs as many free spheres in columns, 1 thread) %.2f x; at the same contacts (the clump stage left out) %.2f x; speed-up 1 -> 2 threads %.2f x", m, c1 / s1, o, c1 / c2
    if (y != "nan") printf ", YADE / Interlock per sphere-step %.1f x", y / c1
    printf "\n"
  }'
done
awk -v c1="$(ns "$c" adaptive 1)" -v c2="$(ns "$c" adaptive 2)" -v s1="$(ns "$s" adaptive 1)" \
    -v f1="$(ns "$c" fixed 1)" -v g1="$(ns "$s" fixed 1)" -v y="$yade_ns" -v o="$(same "$c" adaptive)" \
    -v of="$(same "$c" fixed)" 'BEGIN {
  printf "RESULT clump_ns_1t=%.2f clump_ns_2t=%.2f sphere_ns_1t=%.2f clump_ns_1t_fixed_skin=%.2f sphere_ns_1t_fixed_skin=%.2f yade_ns_1core=%s overhead=%.3f overhead_fixed_skin=%.3f overhead_same_contacts=%.3f overhead_same_contacts_fixed_skin=%.3f speedup_2t=%.3f ratio_vs_yade=%s\n",
         c1, c2, s1, f1, g1, y, c1 / s1, f1 / g1, o, of, c1 / c2, (y == "nan" ? "nan" : sprintf("%.2f", y / c1))
}'
