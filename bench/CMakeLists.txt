# Benchmarks (never timed tests): see bench/README.md.
add_executable(dense_box_bench dense_box.cc)
target_link_libraries(dense_box_bench interlock_dem)
interlock_setup_target(dense_box_bench)
