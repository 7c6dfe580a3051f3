# interlock_fem: the deal.II finite-element continuum (far-field capping and subgrade).
# Each translation unit that includes deal.II FE/LAC headers costs about 20 s and 1.5 GB to
# compile: keep the sources few and focused.
add_library(interlock_fem STATIC
  elastic_column.cc
  )
target_include_directories(interlock_fem PUBLIC ${PROJECT_SOURCE_DIR})
interlock_setup_target(interlock_fem)
# The public headers include <mpi.h> only (deal.II stays behind the implementation), so
# consumers get MPI's include path from here. Plain signature: deal_ii_setup_target uses it.
target_link_libraries(interlock_fem MPI::MPI_CXX)
