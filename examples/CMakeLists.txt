add_subdirectory(avln)

# Small programs that print what a library part does on a real scan (data: AVLN_DATA or ../shared/data).
foreach(name mover_tl memory_graph_demo route_sampling_demo)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${AVLN_WARNINGS})
  target_link_libraries(${name} PRIVATE avln::graph avln::planners)
endforeach()
