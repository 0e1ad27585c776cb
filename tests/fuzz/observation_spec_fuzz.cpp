// Fuzz target: the observation spec JSON a checkpoint stores ("avln/observations",
// policy::ObservationSpec::from_json), written back and read again.
// Usage: observation_spec_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/error.hpp>
#include <avln/policy/observation_spec.hpp>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string json(reinterpret_cast<const char*>(data), size);
    const auto spec = avln::policy::ObservationSpec::from_json(json, "fuzz.pt");
    (void)spec.feature_size();
    (void)spec.encoding();
    if (avln::policy::ObservationSpec::from_json(spec.to_json(), "again") != spec)
      throw std::logic_error("to_json does not read back to the same spec");
  } catch (const avln::Error&) {
  }
  return 0;
}
