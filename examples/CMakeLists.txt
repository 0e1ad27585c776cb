add_subdirectory(avln)
