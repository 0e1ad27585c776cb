// Fuzz target: one REVERIE BBox file (graph::ObjectObservations::load) for a one-viewpoint scan, encoded
// with the vocabulary and with hashed dimensions, and the views read back.
// Usage: bbox_fuzz CORPUS_DIR   (tests/fuzz/run.sh builds and runs it)
#include <avln/graph/error.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/graph/scan_set.hpp>
#include <cstdint>
#include <fuzz_file.hpp>
#include <fuzz_inputs.hpp>
#include <vector>

namespace {

const avln::graph::ScanSet& one_viewpoint_scan() {
  static const avln::graph::ScanSet scans = [] {
    const std::string json = "[{\"image_id\": \"" + avln::fuzz::kBBoxViewpoint +
                             "\", \"pose\": [1,0,0,0, 0,1,0,0, 0,0,1,1.5, 0,0,0,1], \"included\": true, "
                             "\"unobstructed\": [false]}]";
    std::vector<avln::graph::Scan> list;
    list.push_back(avln::graph::Scan::parse(json, avln::fuzz::kBBoxScan, "fuzz scan"));
    return avln::graph::ScanSet::from_scans(std::move(list), 1);
  }();
  return scans;
}

void load_and_read(const avln::graph::ScanSet& scans, const avln::graph::ObjectEncoding& encoding) {
  const auto objects = avln::graph::ObjectObservations::load(avln::fuzz::scratch_dir(), scans, encoding);
  std::vector<float> views(std::size_t{avln::graph::kViewCount} * objects.dim());
  objects.copy_views(avln::fuzz::kBBoxScan, avln::fuzz::kBBoxViewpoint, views);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& scans = one_viewpoint_scan();  // outside the try: a failure here is the target's own
  try {
    avln::fuzz::write_input(avln::fuzz::kBBoxScan + "_" + avln::fuzz::kBBoxViewpoint + ".json", data, size);
    load_and_read(scans, {.threads = 1});
    load_and_read(scans, {.weight = avln::graph::ObjectWeight::binary,
                          .normalisation = avln::graph::Normalisation::l2,
                          .hash_dims = 16,
                          .threads = 1});
  } catch (const avln::Error&) {
  }
  return 0;
}
