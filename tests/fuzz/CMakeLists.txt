# The libFuzzer targets, a project of their own (clang only): the avln libraries rebuilt with coverage
# and sanitizer instrumentation, one fuzz target per parser, and the seed generator.
# Usage: tests/fuzz/run.sh SECONDS   (or: CXX=clang++ cmake -S tests/fuzz -B build-fuzz -G Ninja)
cmake_minimum_required(VERSION 3.25)
project(avln_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "the fuzz targets need clang (libFuzzer): CXX=clang++ cmake -S tests/fuzz ...")
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
set(BUILD_SHARED_LIBS OFF)
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Every translation unit gets coverage feedback and the sanitizers; only the targets link libFuzzer's main.
set(sanitizers address,undefined)
add_compile_options(-fsanitize=fuzzer-no-link,${sanitizers} -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=${sanitizers})

get_filename_component(AVLN_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
include(GNUInstallDirs)
include(${AVLN_ROOT}/cmake/AvlnDependencies.cmake)
include(${AVLN_ROOT}/cmake/AvlnTarget.cmake)
# The libraries as the main project declares them; only what a target links is built.
add_subdirectory(${AVLN_ROOT}/graph graph EXCLUDE_FROM_ALL)
add_subdirectory(${AVLN_ROOT}/evaluation evaluation EXCLUDE_FROM_ALL)
add_subdirectory(${AVLN_ROOT}/planners planners EXCLUDE_FROM_ALL)
# The torch-free part of avln::policy: the observation spec a checkpoint stores, and the error type.
add_library(avln_policy_spec STATIC ${AVLN_ROOT}/policy/src/observation_spec.cpp)
target_include_directories(avln_policy_spec PUBLIC ${AVLN_ROOT}/policy/include)
target_link_libraries(avln_policy_spec PUBLIC avln::planners PRIVATE avln_internal)

add_library(avln_fuzz_support STATIC support/fuzz_file.cpp)
target_include_directories(avln_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
# fuzz_inputs.hpp names the synthetic world options.
target_link_libraries(avln_fuzz_support PUBLIC avln::synthetic)

# avln_add_fuzzer(<name> <libs...>): executable <name>_fuzz from <name>_fuzz.cpp.
function(avln_add_fuzzer name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_compile_options(${name}_fuzz PRIVATE ${AVLN_WARNINGS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name}_fuzz PRIVATE avln_fuzz_support ${ARGN})
endfunction()

avln_add_fuzzer(connectivity avln::graph)
target_include_directories(connectivity_fuzz PRIVATE ${AVLN_ROOT}/graph/src)  # the two readers
target_link_libraries(connectivity_fuzz PRIVATE simdjson::simdjson)
avln_add_fuzzer(r2r_dataset avln::graph)
avln_add_fuzzer(routes avln::planners)
avln_add_fuzzer(results avln::evaluation)
avln_add_fuzzer(bbox avln::graph)
avln_add_fuzzer(feature_tsv avln::graph)
avln_add_fuzzer(feature_cache avln::graph)
avln_add_fuzzer(tokenizer avln::graph)
avln_add_fuzzer(observation_spec avln_policy_spec)

add_executable(make_corpus make_corpus.cpp)
target_compile_options(make_corpus PRIVATE ${AVLN_WARNINGS})
target_link_libraries(make_corpus PRIVATE avln_fuzz_support avln::evaluation avln_policy_spec)
