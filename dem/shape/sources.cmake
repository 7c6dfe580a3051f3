# Particle shapes: surface meshes (STL, OBJ), sphere filling, generated aggregates, gradings.
# Appended to interlock_dem (dem/CMakeLists.txt includes this file).
target_sources(interlock_dem PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/surface_mesh.cc
  ${CMAKE_CURRENT_LIST_DIR}/clump_shape.cc
  ${CMAKE_CURRENT_LIST_DIR}/sphere_fill.cc
  ${CMAKE_CURRENT_LIST_DIR}/aggregate_generator.cc
  ${CMAKE_CURRENT_LIST_DIR}/grading.cc
  )
# The shipped templates (data/templates/) must come out of the generator bit for bit on any
# x86-64 CPU: the shape code is compiled for the baseline x86-64 without fused multiply-add
# contraction, whatever -march=native would allow (different vector units and FMA otherwise
# flip greedy ties in the sphere filling and move spheres; seen between two machines).
set_source_files_properties(
  ${CMAKE_CURRENT_LIST_DIR}/surface_mesh.cc
  ${CMAKE_CURRENT_LIST_DIR}/clump_shape.cc
  ${CMAKE_CURRENT_LIST_DIR}/sphere_fill.cc
  ${CMAKE_CURRENT_LIST_DIR}/aggregate_generator.cc
  ${CMAKE_CURRENT_LIST_DIR}/grading.cc
  PROPERTIES COMPILE_OPTIONS "-march=x86-64;-mtune=generic;-ffp-contract=off")
