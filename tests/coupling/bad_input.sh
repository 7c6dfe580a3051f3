#!/usr/bin/env bash
# Bad input to the coupled scenario through the executable: each case edits one entry of the
# coupled-column example and expects a non-zero exit, a message naming the entry, and no
# finished-looking output (summary.txt, monitors.csv, coupled.pvd).
#   bad_input.sh INTERLOCK_EXECUTABLE examples/coupled_column/column.prm
set -u
exe=$1
base=$2
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"

# case NAME EXPECTED_MESSAGE SED_EXPRESSION
case_() {
  local name=$1 expect=$2 edit=$3
  local dir=$work/$name
  mkdir -p "$dir"
  local out="s|set Directory        = output/coupled_column|set Directory = $dir/out|"
  sed -e "$out" -e "$edit" "$base" > "$dir/input.prm"
  if cmp -s "$dir/input.prm" <(sed -e "$out" "$base"); then
    failed=$((failed + 1)); echo "FAIL $name: the edit changed nothing (stale test)"; return
  fi
  "$exe" "$dir/input.prm" > "$dir/stdout" 2> "$dir/stderr"
  refused "$name" $? "$expect" "$dir/stderr" "$dir/out/summary.txt" "$dir/out/monitors.csv" "$dir/out/coupled.pvd"
}

case_ no_dem_zone "Coupled/FE domain/Mesh/DEM zone is empty" \
  "s|set DEM zone          = 0, 0, -0.2, 0.2, 0.2, -0.1|set DEM zone =|"
case_ radius_does_not_fit "Coupled/DEM zone/Sphere radius = 0.012 m" \
  "s|set Sphere radius        = 0.01|set Sphere radius = 0.012|"
case_ dem_step_above_critical "error: Coupled/Coupling/Sub-steps = 5 gives a DEM step" \
  "s|set Sub-steps   = 0|set Sub-steps = 5|"
case_ consistent_mass "Coupled/FE domain/Time/Mass matrix = consistent" \
  "s|set Mass matrix = lumped|set Mass matrix = consistent|"
case_ gravity_without_settling "Coupled/FE domain/Load/Gravity = 9.81 m/s^2 needs Coupling/Settling time > 0" \
  "s|set Settling time = 0.2|set Settling time = 0|"
case_ negative_settling_time "Coupled/Coupling/Settling time = -0.1 s: must be >= 0" \
  "s|set Settling time = 0.2|set Settling time = -0.1|"
case_ unknown_boundary_id "Coupled/Coupling/Boundary id = 7: the FE mesh has no face with boundary id 7" \
  "s|set Boundary id = 6|set Boundary id = 7|"
case_ faces_not_the_zone "Coupled/Coupling/Boundary id = 5: its FE faces span [0, 0.2] x [0, 0.2]" \
  "s|set Boundary id = 6|set Boundary id = 5|"
case_ negative_stiffness "Coupled/DEM zone/Normal stiffness must be > 0" \
  "s|set Normal stiffness     = 1e6|set Normal stiffness = -1e6|"
case_ zone_outside_mesh "Coupled/FE domain/Mesh/DEM zone" \
  "s|set DEM zone          = 0, 0, -0.2, 0.2, 0.2, -0.1|set DEM zone = 0, 0, -0.5, 0.2, 0.2, -0.1|"
case_ velocity_not_a_vector "Coupled/Coupling/Initial velocity = '0, 1' is not 'vx, vy, vz'" \
  "s|set End time    = 0.06|set End time = 0.06\n    set Initial velocity = 0, 1|"
case_ velocity_against_fixed_base "Coupled/Coupling/Initial velocity: the bottom face is fixed" \
  "s|set End time    = 0.06|set End time = 0.06\n    set Initial velocity = 0, 0, 0.1|"
case_ velocity_through_rigid_zone_wall "Coupled/Coupling/Initial velocity has the x component 0.1 m/s, but the zone's -x face is a rigid wall" \
  "s|set End time    = 0.06|set End time = 0.06\n    set Initial velocity = 0.1, 0, 0|;s|set X min  = roller|set X min = free|;s|set X max  = roller|set X max = free|;s|set Bottom = fixed|set Bottom = roller|"
case_ file_packing_without_file "Coupled/DEM zone/Packing = file needs DEM zone/Sphere file" \
  "s|set Packing              = simple cubic|set Packing = file|"
case_ sphere_file_missing "Coupled/DEM zone/Sphere file: Cannot open the sphere file" \
  "s|set Packing              = simple cubic|set Packing = file\n    set Sphere file = no_such_packing.csv|"

# A geogrid in the column's zone (0.1 m = 5 diameters): the sheet's gap leaves no whole layers.
geogrid="s|set Local damping        = 0.3|set Local damping = 0.3\n    set Reinforcement = geogrid\n    set Geogrid height = -0.15\n    subsection Geogrid\n      set Preset = BG1\n    end|"
case_ geogrid_layers_not_whole "Coupled/DEM zone/Geogrid height = -0.15 m: the lattice below the sheet's gap is" "$geogrid"
case_ geogrid_outside_zone "Coupled/DEM zone/Geogrid height = -0.05 m: the sheet" "$geogrid;s|set Geogrid height = -0.15|set Geogrid height = -0.05|"
case_ geogrid_with_file_packing "Coupled/DEM zone/Reinforcement = geogrid needs Packing = simple cubic" \
  "$geogrid;s|set Packing              = simple cubic|set Packing = file\n    set Sphere file = p.csv|"
case_ geogrid_mass_scaling_below_one "Coupled/DEM zone/Geogrid mass scaling = 0.5: must be >= 1" \
  "$geogrid;s|set Geogrid height = -0.15|set Geogrid height = -0.15\n    set Geogrid mass scaling = 0.5|"

finish "coupling.bad_input"
