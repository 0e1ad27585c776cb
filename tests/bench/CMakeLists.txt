find_package(benchmark REQUIRED)

add_executable(motion_bench motion_bench.cpp)
target_compile_options(motion_bench PRIVATE ${AVLN_WARNINGS})
target_link_libraries(motion_bench PRIVATE avln::planners avln_test_support avln_internal benchmark::benchmark)
