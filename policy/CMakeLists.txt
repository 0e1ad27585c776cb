find_package(Torch REQUIRED)
avln_add_library(policy DEPENDS avln::planners avln::evaluation PRIVATE_DEPENDS avln_internal ${TORCH_LIBRARIES})
# The libtorch translation units share one precompiled <torch/torch.h> (each would otherwise parse it,
# ~17 s and ~1.2 GB apiece); the units that do not include torch skip it.
target_precompile_headers(avln_policy PRIVATE <torch/torch.h>)
set(torch_free_sources src/back_translation.cpp src/instruction_encoder.cpp src/observation_spec.cpp src/training_run.cpp)
set_source_files_properties(${torch_free_sources} PROPERTIES SKIP_PRECOMPILE_HEADERS ON)
# With -DAVLN_SANITIZE_TORCH_UNITS=OFF a sanitizer build leaves the libtorch units uninstrumented, with
# the plain build's flags (docs/sanitizers.md).
avln_uninstrumented(avln_policy AVLN_SANITIZE_TORCH_UNITS INSTRUMENTED ${torch_free_sources})
