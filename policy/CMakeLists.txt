find_package(Torch REQUIRED)
avln_add_library(policy DEPENDS avln::planners PRIVATE_DEPENDS avln_internal ${TORCH_LIBRARIES})
