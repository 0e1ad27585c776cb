// Fuzz target: a feature TSV (graph::read_feature_tsv) of fuzz::kFeatureDim values per view, every row's
// values read.
// Usage: feature_tsv_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/error.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <cstdint>
#include <fuzz_file.hpp>
#include <fuzz_inputs.hpp>
#include <fuzz_sink.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto file = avln::fuzz::write_input("features.tsv", data, size);
    double sum = 0;
    avln::graph::read_feature_tsv(file, avln::fuzz::kFeatureDim, [&](const avln::graph::FeatureRow& row) {
      for (float x : row.features) sum += x;
      sum += static_cast<double>(row.scan.size() + row.viewpoint.size());
    });
    avln::fuzz::keep(sum);
  } catch (const avln::Error&) {
  }
  return 0;
}
