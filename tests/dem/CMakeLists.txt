# DEM verification and unit tests (GoogleTest). Each file is one executable; ctest runs each.
foreach(name contact_law motion neighbor_search input_error measurement clump specimen bond geogrid geogrid_sheet servo shear_box deformable_wall rolling measured_data)
  add_executable(dem_${name}_test ${name}_test.cc)
  target_link_libraries(dem_${name}_test interlock_dem GTest::gtest GTest::gtest_main)
  interlock_setup_target(dem_${name}_test)
  add_test(NAME dem.${name} COMMAND dem_${name}_test)
  set_tests_properties(dem.${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach()

add_subdirectory(shape)

# The model-data loop finds effects hidden in synthetic data (several minutes: simulations).
add_executable(dem_diagnose_test diagnose_test.cc)
target_link_libraries(dem_diagnose_test interlock_dem GTest::gtest GTest::gtest_main)
interlock_setup_target(dem_diagnose_test)
target_compile_definitions(dem_diagnose_test PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           INTERLOCK_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/diagnose")
add_test(NAME dem.diagnose COMMAND dem_diagnose_test)
# About 11 min on this machine kind, but 22 min on 2026-12-20 (the whole suite ran 2x slower
# that day): the limit guards against a hang, not a slow machine.
set_tests_properties(dem.diagnose PROPERTIES TIMEOUT 2700)
