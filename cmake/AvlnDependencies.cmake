# Finds the Debian 12 packages avln builds against (see install-deps.sh).
find_package(Boost 1.74 REQUIRED COMPONENTS graph)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(simdjson REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
# OctoMap: unnamespaced imported targets `octomap` and `octomath` (linked privately by avln::continuous).
find_package(octomap REQUIRED)
# OMPL ships no imported target, only variables: wrap them (see cmake/AvlnOmpl.cmake).
find_package(ompl REQUIRED)
include(${CMAKE_CURRENT_LIST_DIR}/AvlnOmpl.cmake)
# cairo (optional): PNG output of avln draw / plot. Without it those write SVG only.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(cairo QUIET IMPORTED_TARGET GLOBAL cairo)
endif()
if(TARGET PkgConfig::cairo)
  message(STATUS "cairo ${cairo_VERSION}: PNG pictures enabled")
else()
  message(STATUS "cairo not found: PNG pictures disabled (SVG only)")
endif()
