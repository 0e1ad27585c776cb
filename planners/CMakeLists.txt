avln_add_library(planners DEPENDS avln::graph PRIVATE_DEPENDS avln_internal)
