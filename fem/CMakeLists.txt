# interlock_fem: the deal.II finite-element continuum (far-field capping and subgrade).
# Each translation unit that includes deal.II FE/LAC headers costs about 20-40 s and 1.5 GB to
# compile: keep the sources few and focused. Public headers (elastic_column.h,
# elastic_solid_parameters.h, elastic_solid.h, track_foundation.h, huge_pages.h) include <mpi.h> and deal.II's
# base ParameterHandler only; layered_mesh.h and elastic_solid_implementation.h are internal.
add_library(interlock_fem STATIC
  elastic_column.cc
  elastic_solid_parameters.cc
  layered_mesh.cc
  elastic_solid.cc
  elastic_solid_io.cc
  track_foundation.cc
  huge_pages.cc
  )
target_include_directories(interlock_fem PUBLIC ${PROJECT_SOURCE_DIR})
interlock_setup_target(interlock_fem)
# The public headers include <mpi.h> only (deal.II stays behind the implementation), so
# consumers get MPI's include path from here. Plain signature: deal_ii_setup_target uses it.
target_link_libraries(interlock_fem MPI::MPI_CXX)
