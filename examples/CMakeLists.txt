add_subdirectory(avln)

# A small program: OctoMap free-space map of a real scan and an OMPL path through it.
add_executable(ompl_free_space_demo ompl_free_space_demo.cpp)
target_compile_options(ompl_free_space_demo PRIVATE ${AVLN_WARNINGS})
target_link_libraries(ompl_free_space_demo PRIVATE avln::continuous fmt::fmt)
# Small programs that print what a library part does on a real scan (data: AVLN_DATA or ../shared/data).
foreach(name mover_tl memory_graph_demo route_sampling_demo)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${AVLN_WARNINGS})
  target_link_libraries(${name} PRIVATE avln::graph avln::planners)
endforeach()
