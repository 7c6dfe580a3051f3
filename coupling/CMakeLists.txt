# interlock_coupling: the DEM-zone/FE-domain interface (interface.h) and the coupled scenario
# (coupled_scenario.h) — the only library that sees both dem/ and fem/. It includes fem/'s
# public headers only (deal.II FE stays behind ElasticSolid's pimpl), so it compiles fast.
add_library(interlock_coupling STATIC
  coupling_info.cc
  interface.cc
  coupled_scenario.cc
  )
target_include_directories(interlock_coupling PUBLIC ${PROJECT_SOURCE_DIR})
interlock_setup_target(interlock_coupling)
# Plain signature: deal_ii_setup_target links with it, and CMake forbids mixing the two.
target_link_libraries(interlock_coupling interlock_fem interlock_dem Eigen3::Eigen)
