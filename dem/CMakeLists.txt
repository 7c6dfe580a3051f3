# interlock_dem: the DEM engine. Uses deal.II base utilities only (ParameterHandler,
# exceptions, Utilities) — no FE/LAC/grid headers, so it compiles fast.
add_library(interlock_dem STATIC
  contact_laws.cc
  contact_model.cc
  measurements.cc
  neighbor_search.cc
  output.cc
  parameters.cc
  granular_box.cc
  particle_io.cc
  progress.cc
  run_directory.cc
  simulation.cc
  bond_pass.cc
  clump_pass.cc
  sphere_set.cc
  checkpoint.cc
  bond_statistics.cc
  clump.cc
  geogrid.cc
  geogrid_model.cc
  geogrid_tensile.cc
  shear_box.cc
  direct_shear.cc
  specimen.cc
  specimen_scenario.cc
  measured_data.cc
  diagnose.cc
  wall.cc
)
target_include_directories(interlock_dem PUBLIC ${PROJECT_SOURCE_DIR})
include(shape/sources.cmake)
target_link_libraries(interlock_dem OpenMP::OpenMP_CXX Eigen3::Eigen)
interlock_setup_target(interlock_dem)
# The bond pass and the clumps' rotations vectorise only without the errno branch of std::sqrt
# (see bond_pass.cc, clump_pass.cc).
set_source_files_properties(bond_pass.cc clump_pass.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
