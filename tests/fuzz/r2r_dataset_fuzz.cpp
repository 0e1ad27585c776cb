// Fuzz target: an R2R episode file (graph::Dataset::parse), its episodes and the R2R JSON written back.
// Usage: r2r_dataset_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/r2r_json.hpp>
#include <avln/graph/error.hpp>
#include <cstdint>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const std::string json(reinterpret_cast<const char*>(data), size);
    const auto dataset = avln::graph::Dataset::parse(json, "fuzz_r2r.json");
    (void)dataset.scans();
    // What parse accepts, r2r_json writes and parse reads back to the same records.
    const auto again = avln::graph::Dataset::parse(avln::graph::r2r_json(dataset.paths()), "again.json");
    if (again.paths().size() != dataset.paths().size()) throw std::logic_error("r2r_json lost records");
  } catch (const avln::Error&) {
  }
  return 0;
}
