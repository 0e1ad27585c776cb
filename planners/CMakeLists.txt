avln_add_library(planners DEPENDS avln::graph PRIVATE_DEPENDS avln_internal)
# avln::continuous: the OctoMap free-space map and the OMPL bridge (the only users of OctoMap / OMPL).
add_subdirectory(continuous)
