# Installs avln from BUILD_DIR into a fresh prefix and runs the installed programs: avln --help, and
# with libtorch (WITH_LEARN) avln train --help, which the installed avln hands over to the installed
# avln-learn beside it. Invoked by ctest (test name: install.cli).
set(prefix "${BUILD_DIR}/test-tmp/install-cli")
file(REMOVE_RECURSE "${prefix}")
include("${CMAKE_CURRENT_LIST_DIR}/run_checked.cmake")
run_checked(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
run_checked("${prefix}/bin/avln" --help)
if(NOT last_output MATCHES "\n  eval " OR NOT last_output MATCHES "\n  train ")
  message(FATAL_ERROR "installed avln --help does not list eval and train:\n${last_output}")
endif()
if(WITH_LEARN)
  if(NOT EXISTS "${prefix}/bin/avln-learn")
    message(FATAL_ERROR "avln-learn is not installed beside avln")
  endif()
  # An empty PATH: the avln-learn found must be the installed one next to avln.
  run_checked(${CMAKE_COMMAND} -E env PATH= "${prefix}/bin/avln" train follower --help)
  if(NOT last_output MATCHES "Usage: avln train follower")
    message(FATAL_ERROR "installed avln train follower --help:\n${last_output}")
  endif()
endif()
file(REMOVE_RECURSE "${prefix}")
