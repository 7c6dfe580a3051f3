#!/usr/bin/env bash
# Speed comparison on the peer workload of ../shared/bench/ (36,848 spheres in a closed box,
# linear springs with tangential history, 20,000 settling + 10,000 timed steps): Interlock on
# 1 and 2 OpenMP threads and, when installed, LIGGGHTS 3.8 on one core, in this one invocation.
# Interlock runs with its fixed Verlet skin (the default) and with the adaptive one
# (Simulation/Adaptive Verlet skin). Each figure is the best of REPEAT runs (default 2),
# interleaved, since this machine is noisy.
#
#   bench/dense_box.sh            (BUILD_DIR=build by default; builds dense_box_bench if needed)
#
# Prints ns per particle-step and ratios, ending with one machine-readable RESULT line.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
repeat=${REPEAT:-2}
peer_input=$root/../shared/bench/liggghts_dense_box.in
n_spheres=36848
timed_steps=10000

if [[ ! -x $build/bench/dense_box_bench ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release > /dev/null
  cmake --build "$build" --target dense_box_bench -j2
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

best() { # best (smallest) of the numbers given
  printf '%s\n' "$@" | sort -g | head -n1
}

run_interlock() { # threads, fixed|adaptive -> ns per particle-step; also remembers the memory figures
  local out
  out=$(cd "$work" && OMP_NUM_THREADS=$1 OMP_PROC_BIND=true "$build/bench/dense_box_bench" \
        "$root/bench/dense_box.prm" 20000 $timed_steps "$2")
  echo "skin $2 $out" >> "$work/interlock.log"
  echo "$out" | sed -n 's/.*ns_per_particle_step \([0-9.e+-]*\).*/\1/p'
}

run_liggghts() { # -> ns per particle-step from "Loop time of T on 1 procs for 10000 steps"
  (cd "$work" && liggghts -in "$peer_input" -log "$work/liggghts.log" > "$work/liggghts.out" 2>&1)
  local t
  t=$(grep "Loop time of" "$work/liggghts.log" | tail -n1 | awk '{print $4}')
  awk -v t="$t" -v n=$n_spheres -v s=$timed_steps 'BEGIN{printf "%.3f", t*1e9/(n*s)}'
}

have_liggghts=0
if command -v liggghts > /dev/null 2>&1 && [[ -f $peer_input ]]; then have_liggghts=1; fi

one=(); two=(); one_a=(); two_a=(); lig=()
for ((k = 1; k <= repeat; ++k)); do
  echo "round $k/$repeat: interlock 1 thread ..." >&2
  one+=("$(run_interlock 1 fixed)")
  echo "round $k/$repeat: interlock 2 threads ..." >&2
  two+=("$(run_interlock 2 fixed)")
  echo "round $k/$repeat: interlock 1 and 2 threads, adaptive skin ..." >&2
  one_a+=("$(run_interlock 1 adaptive)")
  two_a+=("$(run_interlock 2 adaptive)")
  if ((have_liggghts)); then
    echo "round $k/$repeat: liggghts 1 core ..." >&2
    lig+=("$(run_liggghts)")
  fi
done

ns1=$(best "${one[@]}")
ns2=$(best "${two[@]}")
ns1a=$(best "${one_a[@]}")
ns2a=$(best "${two_a[@]}")
mem=$(grep -o 'bytes_per_sphere_arrays [0-9.]*' "$work/interlock.log" | head -n1 | awk '{printf "%.0f", $2}')
rss=$(grep -o 'bytes_per_sphere_rss [0-9.]*' "$work/interlock.log" | head -n1 | awk '{printf "%.0f", $2}')
cpu=$(grep -m1 "model name" /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')

echo
echo "Dense box, $n_spheres spheres, $timed_steps timed steps, on: $cpu"
printf '  interlock 1 thread    %8.2f ns per particle-step   (runs: %s)\n' "$ns1" "${one[*]}"
printf '  interlock 2 threads   %8.2f ns per particle-step   (runs: %s)\n' "$ns2" "${two[*]}"
speedup=$(awk -v a="$ns1" -v b="$ns2" 'BEGIN{printf "%.2f", a/b}')
echo "  speed-up 1 -> 2 threads: ${speedup}x"
printf '  adaptive skin, 1 thread  %8.2f ns per particle-step   (runs: %s)\n' "$ns1a" "${one_a[*]}"
printf '  adaptive skin, 2 threads %8.2f ns per particle-step   (runs: %s)\n' "$ns2a" "${two_a[*]}"
echo "  memory: ${mem} bytes per sphere in sphere and contact arrays; ${rss} bytes per sphere resident (process total / spheres)"
stage() { # skin, threads, ns of the run, field -> that field of that run's line
  awk -v skin="$1" -v t="$2" -v ns="$3" -v f="$4" '$2 == skin && $6 == t {
      for (k = 1; k < NF; ++k) { if ($k == "ns_per_particle_step") v = $(k + 1); if ($k == f) x = $(k + 1) }
      if (v == ns) { print x; exit } }' "$work/interlock.log"
}
# Where the speed-up is lost: the best runs' time by stage of the time loop.
echo "  by stage (fixed skin), ns per particle-step 1 thread / 2 threads = speed-up:"
for f in ns_pairs ns_spheres ns_rebuilds ns_other; do
  a=$(stage fixed 1 "$ns1" $f); b=$(stage fixed 2 "$ns2" $f)
  awk -v n="${f#ns_}" -v a="$a" -v b="$b" 'BEGIN{printf "    %-9s %7.2f / %6.2f = %.2fx\n", n, a, b, (b > 0 ? a / b : 0)}'
done
if ((have_liggghts)); then
  nsl=$(best "${lig[@]}")
  ratio=$(awk -v l="$nsl" -v a="$ns1" 'BEGIN{printf "%.2f", l/a}')
  printf '  liggghts 1 core       %8.2f ns per particle-step   (runs: %s)\n' "$nsl" "${lig[*]}"
  ratio_a=$(awk -v l="$nsl" -v a="$ns1a" 'BEGIN{printf "%.2f", l/a}')
  echo "  Interlock (1 thread) throughput / LIGGGHTS (1 core): ${ratio}x (adaptive skin: ${ratio_a}x)"
else
  nsl=nan; ratio=nan; ratio_a=nan
  echo "  liggghts not installed (scripts/install-deps --peers): no peer figure"
fi
echo "RESULT ns_1t=$ns1 ns_2t=$ns2 liggghts_ns_1core=$nsl ratio_vs_liggghts=$ratio speedup_2t=$speedup" \
     "adaptive_ns_1t=$ns1a adaptive_ns_2t=$ns2a adaptive_ratio_vs_liggghts=$ratio_a"
