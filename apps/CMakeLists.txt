add_executable(interlock interlock.cc)
target_link_libraries(interlock interlock_coupling interlock_fem interlock_dem)
interlock_setup_target(interlock)
target_compile_definitions(interlock PRIVATE INTERLOCK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
