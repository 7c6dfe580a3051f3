# Particle shapes: surface meshes (STL, OBJ), sphere filling, generated aggregates, gradings.
# Appended to interlock_dem (dem/CMakeLists.txt includes this file).
target_sources(interlock_dem PRIVATE
  )
