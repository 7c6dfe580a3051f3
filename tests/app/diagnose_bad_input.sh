#!/usr/bin/env bash
# Bad measured data and models for `interlock diagnose`: each fails before any simulation with
# a message naming the file (line, column) or entry, a non-zero exit, and no report written.
#   diagnose_bad_input.sh INTERLOCK_EXECUTABLE REPOSITORY_ROOT
set -u
exe=$1
root=$2
source "$(cd "$(dirname "$0")" && pwd)/../check_helpers.sh"
model=$root/examples/diagnose/model.prm

good_header='# test_type = direct shear
# geogrid = none
# normal_stress_kPa = 20
# source = test
# provenance = written by diagnose_bad_input.sh'
good_curve='shear_strain_percent,stress_ratio,normal_strain_percent
0.5,0.4,0.0
1.0,0.7,0.1
2.0,0.9,0.3
3.0,1.0,0.6
4.0,0.95,0.8'

# case_ NAME EXPECTED-TEXT FILE-CONTENT [MODEL]
case_() {
  local name=$1 expect=$2 content=$3 m=${4:-$model}
  local dir=$work/$name
  mkdir -p "$dir/data"
  [[ -n $content ]] && printf '%s\n' "$content" > "$dir/data/test.csv"
  "$exe" diagnose "$dir/data" "$m" --output "$dir/out" > "$dir/stdout" 2> "$dir/stderr"
  refused "$name" $? "$expect" "$dir/stderr" "$dir/out/report.md"
}

case_ no_ratio_column "no column stress_ratio" "$good_header
shear_strain_percent,normal_strain_percent
0.5,0.0
1.0,0.1
2.0,0.3
3.0,0.6
4.0,0.8"
case_ strain_without_unit "column 'shear_strain' states no unit" "$good_header
${good_curve/shear_strain_percent/shear_strain}"
case_ normal_strain_without_unit "column 'normal_strain' states no unit" "$good_header
${good_curve/normal_strain_percent/normal_strain}"
case_ stress_without_unit "normal_stress' states no unit" "${good_header/normal_stress_kPa/normal_stress}
$good_curve"
case_ non_monotonic "shear strain is not increasing at data row 4" "$good_header
shear_strain_percent,stress_ratio
0.5,0.4
1.0,0.7
2.0,0.9
1.5,1.0
4.0,0.95"
case_ zero_normal_stress "needs sigma_n > 0" "${good_header/normal_stress_kPa = 20/normal_stress_kPa = 0}
$good_curve"
case_ single_point "has 1 data point(s): a curve needs at least 5" "$good_header
shear_strain_percent,stress_ratio
1.0,0.7"
case_ no_provenance "'# provenance = ...'" "$(grep -v provenance <<< "$good_header")
$good_curve"
case_ unknown_geogrid "is not one the model has" "${good_header/geogrid = none/geogrid = BX9}
$good_curve"
case_ other_test_type "cannot be represented" "${good_header/direct shear/triaxial}
$good_curve"
case_ not_a_number "is not a number" "$good_header
${good_curve/0.7/abc}"
case_ unknown_feature "Unknown feature 'peak_angle'" "$good_header
# feature peak_angle = 60"
case_ empty_set "holds no test files" ""
sed 's|set Scenario = direct shear|set Scenario = specimen|' "$model" > "$work/specimen_model.prm"
case_ model_not_direct_shear "set Scenario = direct shear" "$good_header
$good_curve" "$work/specimen_model.prm"
"$exe" diagnose "$work/does_not_exist" "$model" > "$work/missing.out" 2>&1
rc=$?
check "missing data set: non-zero exit" test $rc -ne 0
check "missing data set: the message names it" bash -c "tr -s ' \n' '  ' < '$work/missing.out' | grep -q \"does_not_exist' is not a directory\""
"$exe" diagnose "$work/does_not_exist" > "$work/usage.out" 2>&1
rc=$?
check "diagnose without a model: non-zero exit with the usage" bash -c "[[ $rc -ne 0 ]] && grep -q 'needs a data set folder and a model file' '$work/usage.out'"
finish "diagnose bad input"
