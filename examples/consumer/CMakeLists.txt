# A separate project that uses an installed avln: find_package(avln) and link avln::graph.
# Usage: cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<avln install prefix>
cmake_minimum_required(VERSION 3.25)
project(avln_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(avln 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE avln::graph)
