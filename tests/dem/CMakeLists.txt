# DEM verification and unit tests (GoogleTest). Each file is one executable; ctest runs each.
foreach(name contact_law motion neighbor_search input_error measurement clump specimen bond geogrid geogrid_sheet servo shear_box deformable_wall rolling)
  add_executable(dem_${name}_test ${name}_test.cc)
  target_link_libraries(dem_${name}_test interlock_dem GTest::gtest GTest::gtest_main)
  interlock_setup_target(dem_${name}_test)
  add_test(NAME dem.${name} COMMAND dem_${name}_test)
  set_tests_properties(dem.${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach()

add_subdirectory(shape)
