# avln::graph: the graph core (src/), episode data (src/data/) and features (src/features/).
avln_add_library(graph
  DEPENDS Eigen3::Eigen Boost::headers
  PRIVATE_DEPENDS simdjson::simdjson fmt::fmt ZLIB::ZLIB)
target_include_directories(avln_graph PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
# Internal helpers (JSON reading/writing) shared with the other layers; not installed.
add_library(avln_internal INTERFACE)
target_include_directories(avln_internal INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>)
target_link_libraries(avln_internal INTERFACE $<BUILD_INTERFACE:simdjson::simdjson> $<BUILD_INTERFACE:fmt::fmt>)
# avln::synthetic: the seeded synthetic world.
add_subdirectory(synthetic)
