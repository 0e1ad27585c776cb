# avln_add_library(<name> [EXPORT_SET <set>] DEPENDS <targets...> PRIVATE_DEPENDS <targets...>)
# Builds library avln_<name> (alias avln::<name>, exported as avln::<name>) from the calling folder's
# src/**/*.cpp, with the public headers of its include/ folder (installed as they lie there). A layer
# calls it from <layer>/; a sub-target from its own folder (graph/synthetic/, planners/continuous/).
# EXPORT_SET (default avlnTargets) names the install export the target joins.
set(AVLN_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)

function(avln_add_library layer)
  cmake_parse_arguments(ARG "" "EXPORT_SET" "DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  if(NOT ARG_EXPORT_SET)
    set(ARG_EXPORT_SET avlnTargets)
  endif()
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  set(target avln_${layer})
  add_library(${target} ${sources})
  add_library(avln::${layer} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME avln_${layer})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_options(${target} PRIVATE ${AVLN_WARNINGS})
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  install(TARGETS ${target} EXPORT ${ARG_EXPORT_SET}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
