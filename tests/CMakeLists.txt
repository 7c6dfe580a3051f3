add_subdirectory(smoke)
add_subdirectory(dem)
add_subdirectory(app)
