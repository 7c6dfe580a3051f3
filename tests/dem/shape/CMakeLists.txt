# Tests of dem/shape (surface meshes, sphere filling, generated aggregates, gradings).
# Each file is one executable; ctest runs each as dem.shape.<name>.
foreach(name surface_mesh sphere_fill aggregate grading)
  add_executable(dem_shape_${name}_test ${name}_test.cc)
  target_link_libraries(dem_shape_${name}_test interlock_dem GTest::gtest GTest::gtest_main)
  interlock_setup_target(dem_shape_${name}_test)
  # The shipped data (data/templates, data/gradings) is read from the source tree.
  target_compile_definitions(dem_shape_${name}_test PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME dem.shape.${name} COMMAND dem_shape_${name}_test)
  set_tests_properties(dem.shape.${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
endforeach()
