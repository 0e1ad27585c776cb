find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
include(GoogleTest)

# Where the real data lives: AVLN_DATA at test time, else ../shared/data beside the project.
get_filename_component(AVLN_DEFAULT_DATA "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_library(avln_test_support STATIC support/test_data.cpp support/random_scan.cpp support/cli_runner.cpp)
target_include_directories(avln_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
# The build folder is private to the support units, so that the test units' command lines do not depend
# on it (ccache then serves a sanitizer build's uninstrumented test units from the plain build).
target_compile_definitions(avln_test_support PUBLIC AVLN_DEFAULT_DATA="${AVLN_DEFAULT_DATA}"
                           AVLN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PRIVATE AVLN_BINARY_DIR="${PROJECT_BINARY_DIR}")
target_link_libraries(avln_test_support PUBLIC avln::graph GTest::gtest rapidcheck_gtest fmt::fmt)
avln_uninstrumented(avln_test_support AVLN_SANITIZE_TEST_UNITS)

# avln_add_test_suite(<layer> <libs...>): one gtest executable per layer from tests/<layer>/*.cpp.
# ENVIRONMENT <VAR=value...> after the libraries sets the tests' environment.
function(avln_add_test_suite layer)
  cmake_parse_arguments(ARG "" "" "ENVIRONMENT" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*.cpp")
  if(NOT sources)
    return()
  endif()
  add_executable(${layer}_tests ${sources})
  target_compile_options(${layer}_tests PRIVATE ${AVLN_WARNINGS} -Wno-conversion)
  target_link_libraries(${layer}_tests PRIVATE avln_test_support GTest::gtest_main rapidcheck_gtest avln_internal ${ARG_UNPARSED_ARGUMENTS})
  # One ctest entry per executable: each process loads the real scans once (per-case discovery
  # would start hundreds of processes that each reload them).
  add_test(NAME ${layer} COMMAND ${layer}_tests --gtest_brief=1)
  set_tests_properties(${layer} PROPERTIES LABELS ${layer} TIMEOUT 900)
  if(ARG_ENVIRONMENT)
    set_tests_properties(${layer} PROPERTIES ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
  # With -DAVLN_SANITIZE_TEST_UNITS=OFF the test units keep the plain build's flags (docs/sanitizers.md),
  # except the two that ask the compiler whether a sanitizer is on.
  avln_uninstrumented(${layer}_tests AVLN_SANITIZE_TEST_UNITS INSTRUMENTED
                      ${CMAKE_CURRENT_SOURCE_DIR}/continuous/ompl_bridge_test.cpp
                      ${CMAKE_CURRENT_SOURCE_DIR}/examples/input_limits_cli_test.cpp)
endfunction()

avln_add_test_suite(graph avln::synthetic)
# The float16 conversion is private to avln::graph (graph/src/features/float16.hpp).
target_include_directories(graph_tests PRIVATE ${PROJECT_SOURCE_DIR}/graph/src)
avln_add_test_suite(evaluation avln::evaluation avln::synthetic)
avln_add_test_suite(planners avln::planners avln::evaluation avln::synthetic)
# The beam search's frontier is private to avln::planners (planners/src/beam_frontier.hpp).
target_include_directories(planners_tests PRIVATE ${PROJECT_SOURCE_DIR}/planners/src)
avln_add_test_suite(continuous avln::continuous avln::synthetic)
avln_add_test_suite(examples avln::synthetic)
if(TARGET avln::policy)
  avln_add_test_suite(policy avln::policy avln::evaluation avln::synthetic ENVIRONMENT OMP_NUM_THREADS=1)
  # The data-parallel CLI tests compare the checkpoints of avln-learn runs on the CLI tests' small world.
  target_include_directories(policy_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/examples)
  add_dependencies(policy_tests avln avln-learn)
endif()

if(AVLN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# A separate project built against the install tree (find_package(avln) and every avln target).
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DSANITIZE=${AVLN_SANITIZE} -P ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.cmake)
set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 300)
# The installed avln and avln-learn, run from the install tree.
if(TARGET avln-learn)
  set(avln_with_learn ON)
else()
  set(avln_with_learn OFF)
endif()
add_test(NAME install.cli
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWITH_LEARN=${avln_with_learn}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/cli_test.cmake)
set_tests_properties(install.cli PROPERTIES LABELS install TIMEOUT 300)
if(TARGET examples_tests)
  # The LD_PRELOAD library of the kill tests (support/kill_shim.cpp, KillWritersCli.*).
  add_library(avln_kill_shim MODULE support/kill_shim.cpp)
  target_compile_options(avln_kill_shim PRIVATE ${AVLN_WARNINGS})
  target_link_libraries(avln_kill_shim PRIVATE ${CMAKE_DL_LIBS})
  # Under ASan its runtime must come first in LD_PRELOAD, before the shim (docs/sanitizers.md).
  set(avln_kill_preload "$<TARGET_FILE:avln_kill_shim>")
  if(AVLN_SANITIZE MATCHES "address")
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE avln_asan_runtime
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(avln_kill_preload "${avln_asan_runtime}:${avln_kill_preload}")
  endif()
  # On its one unit only, so that the other units' command lines do not name the build folder.
  set_property(SOURCE examples/kill_writers_cli_test.cpp APPEND PROPERTY COMPILE_DEFINITIONS
               AVLN_KILL_SHIM="${avln_kill_preload}")
  add_dependencies(examples_tests avln avln_kill_shim)
  if(TARGET avln::policy)
    target_compile_definitions(examples_tests PRIVATE AVLN_TEST_POLICY_COMMANDS)
    set_tests_properties(examples PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
  endif()
endif()
# The pictures' tests read PNGs back with cairo where the build found it (tests/examples/png_pixels.hpp).
# The headless-browser test of `avln report` is its own entry, skipped (not failed) without chromium.
if(TARGET examples_tests)
  target_link_libraries(examples_tests PRIVATE avln::evaluation)
  if(TARGET PkgConfig::cairo)
    target_link_libraries(examples_tests PRIVATE PkgConfig::cairo)
    target_compile_definitions(examples_tests PRIVATE AVLN_TEST_HAVE_CAIRO)
  endif()
  set_property(TEST examples APPEND PROPERTY ENVIRONMENT "GTEST_FILTER=-ReportBrowser.*")
  add_test(NAME examples.browser COMMAND examples_tests --gtest_filter=ReportBrowser.*)
  set_tests_properties(examples.browser PROPERTIES LABELS examples TIMEOUT 300
                       SKIP_REGULAR_EXPRESSION "chromium not found in PATH")
endif()

# The Python bindings (python/, docs/python.md): their pytest suite (tests/python/, one ctest entry, as
# for the C++ layers) and the installed modules. Needs python3-pytest and python3-numpy at configure time.
if(AVLN_PYTHON_BUILT)
  # Under ASan the interpreter, which is not instrumented, must load the ASan runtime before anything
  # else, and libstdc++ with it (else ASan's __cxa_throw interceptor finds no real __cxa_throw and the
  # first C++ exception aborts): LD_PRELOAD. Python's own allocations at exit are not leak-checked, and
  # pytest captures at the sys level only, so that a report written to fd 2 reaches ctest's output
  # (docs/sanitizers.md).
  set(avln_python_preload "")
  set(avln_python_environment "")
  set(avln_pytest_capture "")
  if(AVLN_SANITIZE MATCHES "address")
    foreach(library libasan.so libstdc++.so)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${library} OUTPUT_VARIABLE path
                      OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(avln_python_preload)
        string(APPEND avln_python_preload ":")
      endif()
      string(APPEND avln_python_preload "${path}")
    endforeach()
    set(avln_python_environment "LD_PRELOAD=${avln_python_preload}"
        "ASAN_OPTIONS=halt_on_error=1:detect_leaks=0:exitcode=23")
    set(avln_pytest_capture --capture=sys)
  endif()
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE python_test_deps
                  OUTPUT_QUIET ERROR_QUIET)
  if(python_test_deps EQUAL 0)
    add_test(NAME python COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${avln_pytest_capture}
                                 --basetemp=${PROJECT_BINARY_DIR}/pytest-tmp ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python PROPERTIES LABELS python TIMEOUT 900
                         ENVIRONMENT "PYTHONPATH=${AVLN_PYTHON_DIR};AVLN_DEFAULT_DATA=${AVLN_DEFAULT_DATA}")
  else()
    message(STATUS "Python binding tests: not run (needs python3-pytest and python3-numpy)")
  endif()
  add_test(NAME install.python
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPYTHON=${Python3_EXECUTABLE}
                   -DPYTHON_DIR=${AVLN_PYTHON_INSTALL_DIR} "-DPYTHON_PRELOAD=${avln_python_preload}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/python_test.cmake)
  set_tests_properties(install.python PROPERTIES LABELS install TIMEOUT 300)
endif()

# Sanitizer builds (AVLN_SANITIZE, docs/sanitizers.md): every test, and every program it starts, runs
# with the sanitizers' options; the Python tests with the ASan runtime preloaded into the interpreter.
if(AVLN_SANITIZE)
  get_property(avln_tests DIRECTORY PROPERTY TESTS)
  set_property(TEST ${avln_tests} APPEND PROPERTY ENVIRONMENT ${AVLN_SANITIZE_ENVIRONMENT})
  # Sanitized code runs several times slower: the examples suite outlived 900 s under ASan on 2 shared
  # cores.
  set_tests_properties(${avln_tests} PROPERTIES TIMEOUT 3600)
  if(TEST python AND avln_python_environment)
    set_property(TEST python APPEND PROPERTY ENVIRONMENT ${avln_python_environment})
  endif()
endif()
