# Wraps the variables of Debian's omplConfig.cmake (no imported target) in an INTERFACE IMPORTED
# target `ompl::ompl`. Included after find_package(ompl), by the build and by avlnConfig.cmake.
if(NOT TARGET ompl::ompl)
  add_library(ompl::ompl INTERFACE IMPORTED)
  set_target_properties(ompl::ompl PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
    INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
