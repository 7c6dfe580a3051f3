#!/usr/bin/env bash
# Bad input to the track-foundation scenario through the executable: each case edits one entry
# of the short example input and expects a non-zero exit, a message naming the entry, and no
# finished-looking output (summary.txt, monitors.csv).
#   bad_input.sh INTERLOCK_EXECUTABLE tests/fem/track_foundation_short.prm
set -u
exe=$1
base=$2
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"

# case NAME EXPECTED_MESSAGE SED_EXPRESSION
case_() {
  local name=$1 expect=$2 edit=$3
  local dir=$work/$name
  mkdir -p "$dir"
  sed -e "s|OUT|$dir/out|" -e "$edit" "$base" > "$dir/input.prm"
  if cmp -s "$dir/input.prm" <(sed -e "s|OUT|$dir/out|" "$base"); then
    failed=$((failed + 1)); echo "FAIL $name: the edit changed nothing (stale test)"; return
  fi
  "$exe" "$dir/input.prm" > "$dir/stdout" 2> "$dir/stderr"
  local rc=$?
  local msg
  msg=$(tr '\n' ' ' < "$dir/stderr" | tr -s ' ')
  local ok=1 why=""
  if [[ $rc -eq 0 ]]; then ok=0; why="exit code 0"; fi
  if [[ "$msg" != *"$expect"* ]]; then ok=0; why="$why; message lacks '$expect'"; fi
  if [[ -e $dir/out/summary.txt || -e $dir/out/monitors.csv ]]; then ok=0; why="$why; finished-looking output written"; fi
  if ((ok)); then
    passed=$((passed + 1)); echo "PASS $name (exit $rc): ${msg:0:160}"
  else
    failed=$((failed + 1)); echo "FAIL $name:$why"; echo "  stderr: $msg"
  fi
}

case_ zero_thickness "Track foundation/Layers/Thicknesses (layer 2, 'capping') = 0 m" \
  "s|set Thicknesses      = 0.30, 0.15, 3.55|set Thicknesses = 0.30, 0, 3.55|"
case_ negative_thickness "Track foundation/Layers/Thicknesses (layer 3, 'subgrade') = -3.55 m" \
  "s|set Thicknesses      = 0.30, 0.15, 3.55|set Thicknesses = 0.30, 0.15, -3.55|"
case_ incompressible "Track foundation/Layers/Poisson's ratios (layer 3, 'subgrade') = 0.5" \
  "s|set Poisson's ratios = 0.30, 0.35, 0.40|set Poisson's ratios = 0.30, 0.35, 0.5|"
case_ poisson_minus_one "Track foundation/Layers/Poisson's ratios (layer 1, 'ballast') = -1" \
  "s|set Poisson's ratios = 0.30, 0.35, 0.40|set Poisson's ratios = -1, 0.35, 0.40|"
case_ zero_modulus "Track foundation/Layers/Young's moduli (layer 2, 'capping') = 0 Pa" \
  "s|set Young's moduli   = 200e6, 80e6, 30e6|set Young's moduli = 200e6, 0, 30e6|"
case_ dem_zone_outside "Track foundation/Mesh/DEM zone = 3, 3, -1, 5, 3.5, 0 lies (partly) outside the mesh" \
  "s|set Polynomial degree = 1|set Polynomial degree = 1\n    set DEM zone = 3, 3, -1, 5, 3.5, 0|"
case_ footprint_outside "Track foundation/Load/Rectangle: the load footprint" \
  "s|set Rectangle       = 0, 1.3, 0, 0.13|set Rectangle = 3.5, 4.5, 0, 0.13|"
case_ time_step_too_large "Track foundation/Time/Time step = 0.02 s is too large for the load" \
  "s|set Time step = 0.01|set Time step = 0.02|"
case_ monitor_point_outside "Track foundation/Output/Monitor points: 'capping top'" \
  "s|capping top: 0, 0, -0.30|capping top: 0, 0, 0.30|"
# Inside the block's box but in the DEM cavity: found only once the mesh exists.
case_ monitor_point_in_cavity "Track foundation/Output/Monitor points: 'cavity' at 2, 2, -2 m lies outside the mesh or in the DEM zone cavity" \
  "s|set Polynomial degree = 1|set Polynomial degree = 1\n    set DEM zone = 1.5, 1.5, -2.5, 2.5, 2.5, -1.5|; s|capping top: 0, 0, -0.30|cavity: 2, 2, -2|"
case_ unknown_history "entry named History does not match" "s|set History         = haversine|set History = square|"

finish "fem.bad_input"
