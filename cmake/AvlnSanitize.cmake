# AVLN_SANITIZE (docs/sanitizers.md): the sanitizers avln's own code is compiled with,
# "address,undefined" (ASan + UBSan) or "thread" (TSan); empty, the default, builds without.
#
# Every target of this project is compiled with AVLN_SANITIZE_OPTIONS and linked with -fsanitize. Two
# options leave groups of units uninstrumented, with exactly the plain build's flags, so that ccache
# serves them from a plain build of the same type (avln_uninstrumented, below): the libtorch units of
# avln::policy (AVLN_SANITIZE_TORCH_UNITS) and the test programs' own units (AVLN_SANITIZE_TEST_UNITS);
# the libraries and programs they test stay instrumented. The sanitized code is built at -O1 (faster
# to compile than -O3, and the usual level for sanitizers).
set(AVLN_SANITIZE "" CACHE STRING "Sanitizers for avln's own code: address,undefined or thread (empty: none)")
set_property(CACHE AVLN_SANITIZE PROPERTY STRINGS "" "address,undefined" "thread")
option(AVLN_SANITIZE_TORCH_UNITS "With AVLN_SANITIZE: instrument the libtorch units of avln::policy too" ON)
option(AVLN_SANITIZE_TEST_UNITS "With AVLN_SANITIZE: instrument the test programs' own units too" ON)

set(AVLN_SANITIZE_OPTIONS "")
if(AVLN_SANITIZE)
  if(NOT AVLN_SANITIZE MATCHES "^(address,undefined|address|undefined|thread)$")
    message(FATAL_ERROR "AVLN_SANITIZE=${AVLN_SANITIZE}: expected address,undefined or thread")
  endif()
  # -fno-sanitize-recover=all: a UBSan finding ends the process (with the sanitizer's exit code), so it
  # fails the test that triggered it instead of printing a line nobody reads.
  set(AVLN_SANITIZE_OPTIONS -fsanitize=${AVLN_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer -O1)
  # Eigen allocates its heap arrays with plain malloc, except under ASan (__SANITIZE_ADDRESS__), where it
  # over-allocates and keeps the original pointer in front of the array. An instrumented unit would then
  # free an array that an uninstrumented unit allocated (an Eigen vector returned across them) by
  # reading before its start: a heap-buffer-overflow, found when these options were first used. So with
  # uninstrumented units every unit uses plain malloc (16-byte aligned on x86-64, ASan's too).
  if(AVLN_SANITIZE MATCHES "address" AND (NOT AVLN_SANITIZE_TORCH_UNITS OR NOT AVLN_SANITIZE_TEST_UNITS))
    list(APPEND AVLN_SANITIZE_OPTIONS -DEIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  add_compile_options(${AVLN_SANITIZE_OPTIONS})
  add_link_options(-fsanitize=${AVLN_SANITIZE})
  message(STATUS "Sanitizers: ${AVLN_SANITIZE} (libtorch units instrumented: ${AVLN_SANITIZE_TORCH_UNITS}, "
                 "test units instrumented: ${AVLN_SANITIZE_TEST_UNITS})")
endif()

# avln_uninstrumented(<target> <option> [INSTRUMENTED <sources...>]): unless <option> (one of the two
# above) is on, compiles <target> without the sanitizer options, except the INSTRUMENTED sources. The
# target's link keeps -fsanitize.
function(avln_uninstrumented target option)
  cmake_parse_arguments(ARG "" "" "INSTRUMENTED" ${ARGN})
  if(NOT AVLN_SANITIZE OR ${option})
    return()
  endif()
  get_target_property(options ${target} COMPILE_OPTIONS)
  list(REMOVE_ITEM options ${AVLN_SANITIZE_OPTIONS})
  set_target_properties(${target} PROPERTIES COMPILE_OPTIONS "${options}")
  if(ARG_INSTRUMENTED)
    set_property(SOURCE ${ARG_INSTRUMENTED} TARGET_DIRECTORY ${target} APPEND PROPERTY COMPILE_OPTIONS
                 ${AVLN_SANITIZE_OPTIONS})
  endif()
endfunction()

# AVLN_SANITIZE_ENVIRONMENT: the runtime options every test of a sanitizer build runs with (ctest's
# ENVIRONMENT, inherited by the programs the CLI tests start): stop at the first report, with an exit
# code of its own (23 for ASan, LSan and UBSan, 66 for TSan, never 1, which is avln's error status), and
# the committed suppressions of third-party code (tests/sanitizers/).
set(AVLN_SANITIZE_ENVIRONMENT "")
set(avln_suppressions "${CMAKE_CURRENT_LIST_DIR}/../tests/sanitizers")
get_filename_component(avln_suppressions "${avln_suppressions}" ABSOLUTE)
if(AVLN_SANITIZE MATCHES "address")
  list(APPEND AVLN_SANITIZE_ENVIRONMENT
       "ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:check_initialization_order=1:exitcode=23"
       "LSAN_OPTIONS=suppressions=${avln_suppressions}/lsan.supp:print_suppressions=0")
endif()
if(AVLN_SANITIZE MATCHES "undefined")
  list(APPEND AVLN_SANITIZE_ENVIRONMENT
       "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1:exitcode=23:suppressions=${avln_suppressions}/ubsan.supp")
endif()
if(AVLN_SANITIZE STREQUAL "thread")
  list(APPEND AVLN_SANITIZE_ENVIRONMENT
       "TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:exitcode=66:suppressions=${avln_suppressions}/tsan.supp")
endif()
