add_subdirectory(avln)

# A small program: OctoMap free-space map of a real scan and an OMPL path through it.
add_executable(ompl_free_space_demo ompl_free_space_demo.cpp)
target_compile_options(ompl_free_space_demo PRIVATE ${AVLN_WARNINGS})
target_link_libraries(ompl_free_space_demo PRIVATE avln::graph avln::planners fmt::fmt)
