# avln::continuous: free space around the navigation graph (OctoMap) and planning in it (OMPL).
# <avln/continuous/ompl_*.hpp> expose OMPL types, so ompl::ompl is public; OctoMap stays private.
# Its own export set, so that an installed avln needs OMPL / OctoMap only for this target.
avln_add_library(continuous EXPORT_SET avlnContinuousTargets
  DEPENDS avln::planners ompl::ompl PRIVATE_DEPENDS avln_internal octomap)
