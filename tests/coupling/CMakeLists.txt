# Coupled DEM-FE verification (GoogleTest against interlock_coupling), on 1 and 2 MPI ranks,
# and the coupled scenario's bad-input paths through the executable. `ctest -L coupling`.
add_executable(coupling_coupled_test coupled_test.cc)
interlock_setup_target(coupling_coupled_test)
target_link_libraries(coupling_coupled_test interlock_mpi_gtest_main interlock_coupling)
foreach(n 1 2)
  add_test(NAME coupling.coupled.np${n}
    COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${n} --allow-run-as-root --oversubscribe
            $<TARGET_FILE:coupling_coupled_test>)
  set_tests_properties(coupling.coupled.np${n} PROPERTIES PROCESSORS ${n} LABELS coupling TIMEOUT 600
    ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
endforeach()

add_test(NAME coupling.bad_input
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:interlock>
          ${PROJECT_SOURCE_DIR}/examples/coupled_column/column.prm)
set_tests_properties(coupling.bad_input PROPERTIES LABELS coupling TIMEOUT 300)

add_executable(coupling_wave_test wave_test.cc)
interlock_setup_target(coupling_wave_test)
target_link_libraries(coupling_wave_test interlock_mpi_gtest_main interlock_coupling)
add_test(NAME coupling.wave
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 1 --allow-run-as-root --oversubscribe
          $<TARGET_FILE:coupling_wave_test>)
set_tests_properties(coupling.wave PROPERTIES LABELS coupling TIMEOUT 600
  ENVIRONMENT "OPENBLAS_NUM_THREADS=1;OMP_NUM_THREADS=1")
