# The Python bindings (python/), built when AVLN_WITH_PYTHON is on and both the Python development files
# (python3-dev) and pybind11 (pybind11-dev) are found; otherwise the build goes on without them.
# The interpreter is the system's /usr/bin/python3 when it exists (Debian's numpy, pytest and networkx
# belong to it), not whichever python3 comes first in PATH; -DPython3_EXECUTABLE=... picks another.
set(AVLN_PYTHON_BUILT OFF)
if(AVLN_WITH_PYTHON)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
    set(AVLN_PYTHON_BUILT ON)
    message(STATUS "Python bindings: built for ${Python3_EXECUTABLE} (${Python3_VERSION}) into ${PROJECT_BINARY_DIR}/python")
  else()
    message(STATUS "Python bindings: not built (needs python3-dev and pybind11-dev; ./install-deps.sh installs them)")
  endif()
endif()
