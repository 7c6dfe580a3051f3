#!/usr/bin/env bash
# Each user-triggerable error path of `interlock`: a clear message naming the entry or file,
# a non-zero exit, and no output that looks like a finished result.
#   bad_input.sh INTERLOCK_EXECUTABLE
set -u
exe=$1
here=$(cd "$(dirname "$0")" && pwd)
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"

# case NAME EXPECTED_MESSAGE SED_EXPRESSION [EXTRA_FILE_NAME EXTRA_FILE_TEXT]
case_() {
  local name=$1 expect=$2 edit=$3
  local dir=$work/$name
  mkdir -p "$dir"
  sed -e "s|OUT|$dir/out|" -e "$edit" "$here/base.prm" > "$dir/input.prm"
  if [[ $# -ge 5 ]]; then printf '%b' "$5" > "$dir/$4"; fi
  "$exe" "$dir/input.prm" > "$dir/stdout" 2> "$dir/stderr"
  refused "$name" $? "$expect" "$dir/stderr" "$dir/out/summary.txt" "$dir/out/series.csv" "$dir/out/spheres.csv"
}

case_ negative_radius   "Particles/Radius"           's|set Radius          = 0.002|set Radius = -0.002|'
case_ zero_density      "Particles/Density"          's|set Source          = lattice|set Source = lattice\n  set Density = 0|'
case_ negative_stiffness "Contact/Normal stiffness"  's|set Normal stiffness     = 4.82e5|set Normal stiffness = -1|'
case_ negative_friction "Contact/Friction coefficient" 's|set Friction coefficient = 0.5|set Friction coefficient = -0.1|'
case_ time_step_above_critical "exceeds Simulation/Time step safety" 's|set Time step        = 2e-6|set Time step = 1e-4|'
case_ sphere_outside_walls "outside Walls/Box" 's|set Source          = lattice|set Source = csv\n  set CSV file = spheres.csv|' \
  spheres.csv 'x,y,z,radius\n0.01,0.01,0.01,0.002\n0.01,0.01,0.5,0.002\n'
case_ heavy_overlap "overlap heavily" 's|set Source          = lattice|set Source = csv\n  set CSV file = spheres.csv|' \
  spheres.csv 'x,y,z,radius\n0.010,0.01,0.01,0.002\n0.012,0.01,0.01,0.002\n'
case_ missing_csv "Cannot open the sphere file" 's|set Source          = lattice|set Source = csv\n  set CSV file = nowhere.csv|'
case_ bad_csv_value "line 3" 's|set Source          = lattice|set Source = csv\n  set CSV file = spheres.csv|' \
  spheres.csv 'x,y,z,radius\n0.01,0.01,0.01,0.002\n0.01,zz,0.01,0.002\n'
case_ unknown_entry "Time stepp" 's|set Time step        = 2e-6|set Time stepp = 2e-6|'
case_ malformed_value "Time step" 's|set Time step        = 2e-6|set Time step = fast|'
case_ bad_extra_wall "Walls/Extra walls" 's|set Box = 0, 0, 0, 0.02, 0.02, 0.03|set Box = 0, 0, 0, 0.02, 0.02, 0.03\n  set Extra walls = triangle 0 0 0 1 1|'
# A state that is not finite (a sphere thrown at 1e300 m/s: its kinetic energy overflows) stops
# with the step and the sphere before anything is written. (The mid-run path — FAILED.txt and
# series.csv.incomplete — is covered by the engine test EngineErrors.NonFiniteStateStopsWithStepAndSphere
# for the message; no input is known that overflows only later.)
case_ non_finite_state "Non-finite force or motion at step 0" 's|set Source          = lattice|set Source = csv\n  set CSV file = spheres.csv|' \
  spheres.csv 'x,y,z,radius,vx,vy,vz\n0.01,0.01,0.01,0.002,1e300,0,0\n0.01,0.01,0.02,0.002,0,0,0\n'
# A missing input file.
if "$exe" "$work/none.prm" > /dev/null 2> "$work/none.err"; then
  failed=$((failed + 1)); echo "FAIL missing_input: exit 0"
elif grep -q "does not exist" "$work/none.err"; then
  passed=$((passed + 1)); echo "PASS missing_input"
else
  failed=$((failed + 1)); echo "FAIL missing_input: $(cat "$work/none.err")"
fi

# Command-line overrides (--set SUBSECTION/ENTRY=VALUE): refused as the same line in the file
# would be, and a stray argument after the file is refused rather than ignored.
set_case() { # NAME EXPECTED_MESSAGE ARGUMENTS-AFTER-THE-FILE...
  local name=$1 expect=$2 dir=$work/$1
  shift 2
  mkdir -p "$dir"
  sed -e "s|OUT|$dir/out|" "$here/base.prm" > "$dir/input.prm"
  "$exe" "$dir/input.prm" "$@" > "$dir/stdout" 2> "$dir/stderr"
  refused "$name" $? "$expect" "$dir/stderr" "$dir/out/summary.txt" "$dir/out/series.csv" "$dir/out/spheres.csv"
}
set_case set_unknown_entry "--set 'Simulation/Time stepp=2e-6': No entry with name <Time stepp>" \
  --set "Simulation/Time stepp=2e-6"
set_case set_unknown_subsection "no such subsection to be entered: Simulaton" --set "Simulaton/Time step=2e-6"
set_case set_off_pattern "does not match the given pattern" --set "Simulation/Time step=fast"
set_case set_without_value "give SUBSECTION/ENTRY=VALUE" --set "Simulation/Time step"
set_case set_applied "exceeds Simulation/Time step safety" --set "Simulation/Time step=1e-4"
set_case stray_argument "unexpected argument 'extra.prm'" extra.prm
set_case set_without_argument "--set needs SUBSECTION/ENTRY=VALUE" --set

# An override that runs: the output directory and end time from the command line, recorded in
# used_parameters.prm; the file's own Output directory stays empty.
dir=$work/set_run
mkdir -p "$dir"
sed -e "s|OUT|$dir/from_file|" "$here/base.prm" > "$dir/input.prm"
"$exe" "$dir/input.prm" --set "Simulation/Output directory=$dir/from_command_line" \
  --set " Simulation / End time = 0.001 " > "$dir/stdout" 2> "$dir/stderr"
check "set_run: exits 0" test $? -eq 0
check "set_run: writes into the overriding Output directory, not the file's" \
  bash -c "test -s '$dir/from_command_line/series.csv' && test ! -e '$dir/from_file'"
check "set_run: used_parameters.prm records both overrides" bash -c "
  grep -Eq 'set End time +=  *0\.001( |\$)' '$dir/from_command_line/used_parameters.prm' &&
  grep -Eq 'set Output directory +=  *$dir/from_command_line( |\$)' '$dir/from_command_line/used_parameters.prm'"
check "set_run: the series ends at the overriding end time, 0.001 s" \
  awk -F, '!/^#/ && NR > 1 { t = $1 } END { exit !(t > 0.00099 && t < 0.00101) }' "$dir/from_command_line/series.csv"

finish "app.bad_input"
