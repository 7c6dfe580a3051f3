# Smoke tests: one per dependency (MPI, Trilinos, HDF5, Eigen, p4est) and one per library
# built on them (fem, coupling). Each is a GoogleTest executable named smoke_<x>, registered
# as the ctest test smoke.<x>.

# main() that initialises MPI before GoogleTest; other test folders link it too.
add_library(interlock_mpi_gtest_main STATIC mpi_gtest_main.cc)
interlock_setup_target(interlock_mpi_gtest_main)
# Plain signature throughout: deal_ii_setup_target uses it, and CMake forbids mixing.
target_link_libraries(interlock_mpi_gtest_main GTest::gtest)

# interlock_smoke_test(<name> <source> [LIBRARIES ...] [MPI_RANKS n])
# MPI_RANKS given: run under mpiexec with n ranks; otherwise run as a plain (singleton) process.
function(interlock_smoke_test name source)
  cmake_parse_arguments(PARSE_ARGV 2 ARG "" "MPI_RANKS" "LIBRARIES")
  add_executable(smoke_${name} ${source})
  interlock_setup_target(smoke_${name})
  target_link_libraries(smoke_${name} interlock_mpi_gtest_main ${ARG_LIBRARIES})
  if(ARG_MPI_RANKS)
    add_test(NAME smoke.${name}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ARG_MPI_RANKS}
              --allow-run-as-root --oversubscribe $<TARGET_FILE:smoke_${name}>)
    set_tests_properties(smoke.${name} PROPERTIES PROCESSORS ${ARG_MPI_RANKS})
  else()
    add_test(NAME smoke.${name} COMMAND $<TARGET_FILE:smoke_${name}>)
  endif()
  set_tests_properties(smoke.${name} PROPERTIES LABELS smoke TIMEOUT 120)
endfunction()

# The smoke tests need deal.II built with the dependencies they exercise.
foreach(_feature MPI P4EST TRILINOS HDF5)
  if(NOT DEAL_II_WITH_${_feature})
    message(FATAL_ERROR "tests/smoke: deal.II was configured without ${_feature}; install "
      "Debian's libdeal.ii-dev (scripts/install-deps), which has MPI, p4est, Trilinos and HDF5.")
  endif()
endforeach()

interlock_smoke_test(mpi mpi_test.cc MPI_RANKS 2)
interlock_smoke_test(trilinos trilinos_test.cc MPI_RANKS 2)
# HDF5 is deal.II's (Debian's Open MPI build): its include path and libhdf5 come with
# interlock_setup_target. No find_package(HDF5): it would pick the serial build and put two
# libhdf5 into one executable.
interlock_smoke_test(hdf5 hdf5_test.cc)
interlock_smoke_test(eigen eigen_test.cc LIBRARIES Eigen3::Eigen)
interlock_smoke_test(p4est p4est_test.cc MPI_RANKS 2)
interlock_smoke_test(fem fem_test.cc LIBRARIES interlock_fem MPI_RANKS 2)
interlock_smoke_test(build_info build_info_test.cc LIBRARIES interlock_coupling)
