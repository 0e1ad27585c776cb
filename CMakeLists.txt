cmake_minimum_required(VERSION 3.25)
project(avln VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Graph-centric toolkit for vision-language navigation (R2R / Matterport3D)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
option(BUILD_SHARED_LIBS "Build avln as shared libraries" ON)
option(AVLN_BUILD_TESTS "Build the tests" ON)
option(AVLN_BUILD_BENCHMARKS "Build the benchmarks" ON)
option(AVLN_WITH_TORCH "Build the learned policies (libtorch)" ON)
option(AVLN_WITH_PYTHON "Build the Python bindings when Python's development files and pybind11 are found" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

include(GNUInstallDirs)
include(cmake/AvlnDependencies.cmake)
include(cmake/AvlnTarget.cmake)
include(cmake/AvlnSanitize.cmake)

set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

add_subdirectory(graph)
add_subdirectory(evaluation)
add_subdirectory(planners)
if(AVLN_WITH_TORCH)
  add_subdirectory(policy)
endif()
add_subdirectory(examples)
include(cmake/AvlnPython.cmake)

if(AVLN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/AvlnInstall.cmake)
