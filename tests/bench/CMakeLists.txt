# One Google Benchmark executable per tests/bench/<name>_bench.cpp, linked with every avln library.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  if(name STREQUAL "follower_bench" AND NOT TARGET avln::policy)
    continue()
  endif()
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE ${AVLN_WARNINGS})
  target_compile_definitions(${name} PRIVATE AVLN_DEFAULT_DATA="${AVLN_DEFAULT_DATA}")
  target_link_libraries(${name} PRIVATE avln::graph avln::synthetic avln::evaluation avln::planners avln::continuous
                        avln_internal avln_test_support
                        benchmark::benchmark)
  if(name STREQUAL "follower_bench")
    target_link_libraries(${name} PRIVATE avln::policy)
  endif()
endforeach()
