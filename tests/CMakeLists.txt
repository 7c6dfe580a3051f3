add_subdirectory(smoke)
add_subdirectory(dem)
add_subdirectory(fem)
add_subdirectory(app)
