avln_add_library(planners DEPENDS avln::graph ompl::ompl PRIVATE_DEPENDS avln_internal)
