# Particle shapes: surface meshes (STL, OBJ), sphere filling, generated aggregates, gradings.
# Appended to interlock_dem (dem/CMakeLists.txt includes this file).
target_sources(interlock_dem PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/surface_mesh.cc
  ${CMAKE_CURRENT_LIST_DIR}/clump_shape.cc
  ${CMAKE_CURRENT_LIST_DIR}/sphere_fill.cc
  ${CMAKE_CURRENT_LIST_DIR}/aggregate_generator.cc
  ${CMAKE_CURRENT_LIST_DIR}/grading.cc
  )
