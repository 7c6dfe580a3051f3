# interlock_coupling: the DEM-zone/FE-domain interface and the coupled time loop — the only
# library that sees both dem/ and fem/. For now it holds only the build description; the
# links to both libraries are in place so the dependency direction is fixed from the start.
add_library(interlock_coupling STATIC
  coupling_info.cc
  )
target_include_directories(interlock_coupling PUBLIC ${PROJECT_SOURCE_DIR})
interlock_setup_target(interlock_coupling)
# Plain signature: deal_ii_setup_target links with it, and CMake forbids mixing the two.
target_link_libraries(interlock_coupling interlock_fem interlock_dem Eigen3::Eigen)
