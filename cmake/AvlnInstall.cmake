# Package config so that a consumer project can find_package(avln) and link avln::graph,
# avln::synthetic, avln::evaluation, avln::planners (and avln::policy when built) without OMPL or
# OctoMap; avln::continuous comes with them when OMPL is found (find_package(avln COMPONENTS continuous)
# requires it).
include(CMakePackageConfigHelpers)
set(AVLN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/avln)
install(EXPORT avlnTargets NAMESPACE avln:: DESTINATION ${AVLN_CMAKE_DIR})
install(EXPORT avlnContinuousTargets NAMESPACE avln:: DESTINATION ${AVLN_CMAKE_DIR})
configure_package_config_file(cmake/avlnConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/avlnConfig.cmake INSTALL_DESTINATION ${AVLN_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/avlnConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/avlnConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/avlnConfigVersion.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/cmake/AvlnOmpl.cmake
        DESTINATION ${AVLN_CMAKE_DIR})
