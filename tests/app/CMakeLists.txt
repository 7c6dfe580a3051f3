# Application tests: the executable's error paths and the examples' short CI runs.
add_test(NAME app.bad_input COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.sh $<TARGET_FILE:interlock>)
add_test(NAME app.examples COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/example_runs.sh $<TARGET_FILE:interlock> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.bad_input app.examples PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
add_test(NAME app.specimen COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/specimen_runs.sh $<TARGET_FILE:interlock> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.specimen PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
add_test(NAME app.geogrid_tensile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/geogrid_tensile_runs.sh $<TARGET_FILE:interlock> ${PROJECT_SOURCE_DIR})
set_tests_properties(app.geogrid_tensile PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
