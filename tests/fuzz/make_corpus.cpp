// Seed corpora of the fuzz targets, one folder per target: files of the synthetic world
// (fuzz::world_options) and, when a data folder is given, a few small real files or excerpts of them.
// Usage: make_corpus OUT_DIR [DATA_DIR]
#include <algorithm>
#include <avln/evaluation/results.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/r2r_json.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/io.hpp>
#include <avln/policy/observation_spec.hpp>
#include <cstdio>
#include <filesystem>
#include <fuzz_inputs.hpp>
#include <span>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using avln::graph::write_text_file_atomic;

// The `count` smallest regular files of `dir` whose name ends in `suffix`, at least `min_bytes` long.
std::vector<fs::path> smallest_files(const fs::path& dir, const std::string& suffix, std::size_t count,
                                     std::uintmax_t min_bytes = 0) {
  std::vector<std::pair<std::uintmax_t, fs::path>> files;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.is_regular_file() && entry.path().string().ends_with(suffix) && entry.file_size() >= min_bytes)
      files.emplace_back(entry.file_size(), entry.path());
  std::sort(files.begin(), files.end());
  std::vector<fs::path> out;
  for (std::size_t i = 0; i < std::min(count, files.size()); ++i) out.push_back(files[i].second);
  return out;
}

// A BBox file with its top-level key (its viewpoint) renamed to the BBox target's viewpoint.
std::string as_bbox_seed(const std::string& text, const std::string& file_stem) {
  const std::string viewpoint = file_stem.substr(file_stem.rfind('_') + 1);
  std::string out = text;
  if (const auto at = out.find('"' + viewpoint + '"'); at != std::string::npos)
    out.replace(at + 1, viewpoint.size(), avln::fuzz::kBBoxViewpoint);
  return out;
}

// Results of `episodes`: each follows its reference path (heading and elevation 0).
std::vector<avln::graph::EpisodeResult> follow_paths(std::span<const avln::graph::Episode> episodes) {
  std::vector<avln::graph::EpisodeResult> out;
  for (const auto& episode : episodes) {
    avln::graph::EpisodeResult result{episode.instr_id, {}};
    for (const auto& viewpoint : episode.path) result.trajectory.push_back({viewpoint, 0.0, 0.0});
    out.push_back(std::move(result));
  }
  return out;
}

void write_results_seeds(const fs::path& dir, const std::string& name,
                         const std::vector<avln::graph::EpisodeResult>& results) {
  avln::evaluation::write_results(dir / (name + ".json"), results);
  avln::evaluation::write_results(dir / (name + ".json.gz"), results);
}

// Three rows of kFeatureDim values per view, "\r\n"-terminated like Python's csv writer.
std::string feature_tsv() {
  std::string out;
  std::vector<float> values(36 * avln::fuzz::kFeatureDim);
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(r) + 0.25f * float(i);
    out += avln::graph::format_feature_row(avln::fuzz::kCacheScan, avln::fuzz::kCacheViewpoints[r], values);
  }
  return out;
}

// The cache seeds: the file behind a switch byte (feature_cache_fuzz.cpp), with and without the fix-up.
void write_cache_seeds(const fs::path& dir, const fs::path& tsv) {
  for (const auto type : {avln::graph::FeatureType::float32, avln::graph::FeatureType::float16}) {
    const fs::path cache = dir / "cache.tmp";
    avln::graph::build_feature_cache(tsv, cache, avln::fuzz::kFeatureDim, type);
    const std::string bytes = avln::graph::read_text_file(cache);
    fs::remove(cache);
    const std::string name = std::string(avln::enum_name(type));
    write_text_file_atomic(dir / (name + "_checked.bin"), '\0' + bytes);
    write_text_file_atomic(dir / (name + "_fixed.bin"), '\1' + bytes);
  }
}

std::vector<avln::policy::ObservationSpec> observation_specs() {
  using avln::policy::ObservationSpec;
  ObservationSpec words;
  words.vocabulary = {"chair", "table", "kitchen"};
  ObservationSpec hashed;
  hashed.hash_dims = 64;
  hashed.weight = avln::graph::ObjectWeight::binary;
  hashed.normalisation = avln::graph::Normalisation::none;
  hashed.allow_missing = true;
  ObservationSpec tied = words;
  tied.view_encoding = avln::policy::ViewEncoding::tied_words;
  tied.graph_features = true;
  tied.angle_size = 4;
  return {words, hashed, tied};
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: make_corpus OUT_DIR [DATA_DIR]\n");
    return 2;
  }
  const fs::path out = argv[1];
  const fs::path data = argc == 3 ? fs::path(argv[2]) : fs::path();
  const auto world = avln::graph::SyntheticWorld::generate(avln::fuzz::world_options());
  for (const char* target : {"connectivity", "r2r_dataset", "routes", "results", "bbox", "feature_tsv",
                             "feature_cache", "tokenizer", "observation_spec"})
    fs::create_directories(out / target);

  std::vector<avln::graph::Dataset> datasets;
  for (const auto& [file, text] : world.files()) {
    const std::string name = fs::path(file).filename().string();
    if (file.starts_with("connectivity/") && file.ends_with(".json")) {
      write_text_file_atomic(out / "connectivity" / name, text);
    } else if (file.starts_with("R2R/")) {
      write_text_file_atomic(out / "r2r_dataset" / name, text);
      write_text_file_atomic(out / "routes" / name, text);
      datasets.push_back(avln::graph::Dataset::parse(text, file));
    } else if (file.starts_with("BBox/") && fs::path(file).stem().string().ends_with('0')) {
      write_text_file_atomic(out / "bbox" / name, as_bbox_seed(text, fs::path(file).stem().string()));
    }
  }
  // Routes as `avln routes sample` writes them: no instructions.
  auto routes = datasets.front().paths();
  for (auto& record : routes) record.instructions.clear();
  write_text_file_atomic(out / "routes" / "sampled_routes.json", avln::graph::r2r_json(routes));
  for (const auto& dataset : datasets) {
    const std::string stem = fs::path(dataset.source()).stem().string();
    write_results_seeds(out / "results", stem, follow_paths(dataset.episodes()));
    for (const auto& episode : dataset.episodes())
      if (!episode.instruction.empty()) {
        write_text_file_atomic(out / "tokenizer" / (stem + ".txt"), episode.instruction + "\n");
        break;
      }
  }
  write_text_file_atomic(out / "results" / "dict.json",
                         R"({"7_0": {"instr_id": "7_0", "trajectory": [["a", 0, 0], ["b", 1.5, -0.5]]},)"
                         R"( "7_1": [["a", 0, 0]]})");
  std::vector<const avln::graph::Dataset*> train{&datasets.front()};
  avln::graph::Vocabulary::build(train, 1).save(out / "tokenizer" / "vocab.txt");

  const fs::path tsv = out / "feature_tsv" / "rows.tsv";
  write_text_file_atomic(tsv, feature_tsv());
  write_cache_seeds(out / "feature_cache", tsv);
  const auto specs = observation_specs();
  for (std::size_t i = 0; i < specs.size(); ++i)
    write_text_file_atomic(out / "observation_spec" / ("spec" + std::to_string(i) + ".json"),
                           specs[i].to_json());

  if (!data.empty()) {
    for (const auto& file : smallest_files(data / "connectivity", "_connectivity.json", 3))
      fs::copy_file(file, out / "connectivity" / file.filename(), fs::copy_options::overwrite_existing);
    for (const auto& file : smallest_files(data / "BBox", ".json", 5, 1000))
      write_text_file_atomic(out / "bbox" / file.filename(),
                             as_bbox_seed(avln::graph::read_text_file(file), file.stem().string()));
    const auto val_seen = avln::graph::Dataset::load(data / "R2R" / "R2R_val_seen.json");
    const auto excerpt = std::span(val_seen.paths()).first(std::min<std::size_t>(5, val_seen.paths().size()));
    write_text_file_atomic(out / "r2r_dataset" / "R2R_val_seen_excerpt.json", avln::graph::r2r_json(excerpt));
    const auto results =
        avln::evaluation::read_results(data / "reference" / "val_seen" / "random_agent.json.gz");
    write_results_seeds(
        out / "results", "random_agent_excerpt",
        {results.begin(), results.begin() + std::min<std::ptrdiff_t>(5, std::ssize(results))});
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "make_corpus: %s\n", e.what());
  return 1;
}
