# FEM verification and unit tests (GoogleTest, interlock_fem's public API only, so they
# compile without deal.II's FE headers), each registered on the MPI rank counts given, and
# the track-foundation example's application tests. Run with `ctest -L fem`.

# interlock_fem_test(<name> RANKS n...): executable fem_<name>_test from <name>_test.cc,
# ctest tests fem.<name>.np<n> under mpiexec with n ranks.
function(interlock_fem_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "TIMEOUT" "RANKS")
  add_executable(fem_${name}_test ${name}_test.cc)
  interlock_setup_target(fem_${name}_test)
  # Plain signature: deal_ii_setup_target uses it, and CMake forbids mixing.
  target_link_libraries(fem_${name}_test interlock_mpi_gtest_main interlock_fem)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  foreach(n ${ARG_RANKS})
    add_test(NAME fem.${name}.np${n}
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --allow-run-as-root --oversubscribe
              $<TARGET_FILE:fem_${name}_test>)
    # Debian's OpenBLAS keeps a spinning helper thread per process unless told otherwise; on
    # 2 cores with 2 ranks that steals a core.
    set_tests_properties(fem.${name}.np${n} PROPERTIES PROCESSORS ${n} LABELS fem TIMEOUT ${ARG_TIMEOUT}
      ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
  endforeach()
endfunction()

interlock_fem_test(static RANKS 1 2)
interlock_fem_test(boussinesq RANKS 2)
interlock_fem_test(dynamic RANKS 1 2)
interlock_fem_test(interface RANKS 1 2)
interlock_fem_test(input_error RANKS 1)

# The executable: bad input exits non-zero naming the entry; the example's short variant
# runs on 2 ranks and writes what the README promises.
add_test(NAME fem.bad_input
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:interlock> ${CMAKE_CURRENT_SOURCE_DIR}/track_foundation_short.prm)
add_test(NAME fem.track_foundation_example
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/track_foundation_run.sh $<TARGET_FILE:interlock>
          ${CMAKE_CURRENT_SOURCE_DIR}/track_foundation_short.prm ${PROJECT_SOURCE_DIR} ${MPIEXEC_EXECUTABLE})
set_tests_properties(fem.bad_input fem.track_foundation_example PROPERTIES LABELS fem TIMEOUT 300
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
set_tests_properties(fem.track_foundation_example PROPERTIES PROCESSORS 2)
