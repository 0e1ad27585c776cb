# avln::synthetic: seeded synthetic houses, their graphs, annotations and routes in the real formats.
avln_add_library(synthetic DEPENDS avln::graph PRIVATE_DEPENDS avln_internal)
