// `avln observations`: build / inspect the feature cache of a CNN feature TSV; summarise the REVERIE
// object annotations of a BBox folder.
#include <fmt/format.h>

#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <avln/graph/progress.hpp>
#include <avln/graph/scan_set.hpp>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "input_folder.hpp"
#include "output_path.hpp"

namespace avln::cli {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

const char* type_name(graph::FeatureType type) {
  return type == graph::FeatureType::float16 ? "float16" : "float32";
}

struct CacheOptions {
  std::string tsv;
  std::string cache;
  std::size_t dim = 2048;
  bool float16 = false;
  bool quiet = false;
  bool overwrite = false;
};

void run_cache(const CacheOptions& o) {
  refuse_existing_output(o.cache, o.overwrite, "cache");
  const auto type = o.float16 ? graph::FeatureType::float16 : graph::FeatureType::float32;
  const auto start = Clock::now();
  graph::Progress progress(std::cerr, graph::progress_style(stderr, o.quiet), "viewpoints", 0, 5.0);
  const std::size_t rows =
      graph::build_feature_cache(o.tsv, o.cache, o.dim, type, [&](std::size_t n) { progress.update(n); });
  progress.finish();
  if (o.quiet) return;
  fmt::print("{}: {} viewpoints, D = {}, {}, {} bytes, built in {:.2f} s\n", o.cache, rows, o.dim,
             type_name(type), std::filesystem::file_size(o.cache), seconds_since(start));
}

void run_info(const std::string& path) {
  const auto start = Clock::now();
  const auto cache = graph::FeatureCache::open(path);
  fmt::print("{}: {} viewpoints, D = {}, {}, {} bytes, opened in {:.4f} s\n", path, cache.size(), cache.dim(),
             type_name(cache.type()), std::filesystem::file_size(path), seconds_since(start));
}

struct ObjectsOptions {
  std::string bbox;
  std::string connectivity;
  std::size_t min_count = 1;
  bool allow_missing = false;
};

void run_objects(const ObjectsOptions& o) {
  require_folder(o.connectivity, "--connectivity");
  const auto scans = graph::ScanSet::load(o.connectivity);
  graph::ObjectEncoding encoding;
  encoding.min_count = o.min_count;
  encoding.allow_missing = o.allow_missing;
  const auto start = Clock::now();
  const auto objects = graph::ObjectObservations::load(o.bbox, scans, encoding);
  const double elapsed = seconds_since(start);
  fmt::print("{}: {} viewpoints ({} missing), vocabulary {} words, loaded in {:.3f} s\n", o.bbox,
             objects.size(), objects.missing(), objects.dim(), elapsed);
  const std::size_t shown = std::min<std::size_t>(objects.vocabulary().size(), 10);
  fmt::print("most frequent: {}\n", fmt::join(objects.vocabulary().begin(),
                                              objects.vocabulary().begin() + static_cast<long>(shown), " "));
}

}  // namespace

void add_observations_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("observations", "CNN feature caches and object annotations");
  cmd->require_subcommand(1);

  auto cache_options = std::make_shared<CacheOptions>();
  auto* cache = cmd->add_subcommand("cache", "convert a feature TSV into a memory-mapped cache");
  cache->add_option("tsv", cache_options->tsv, "TSV: scanId viewpointId image_w image_h vfov base64-features")
      ->required();
  cache->add_option("cache", cache_options->cache, "cache file to write")->required();
  cache->add_option("--dim", cache_options->dim, "feature size D of one view")->capture_default_str();
  cache->add_flag("--float16", cache_options->float16, "store half precision (half the size)");
  cache->add_flag("--quiet", cache_options->quiet, "no progress and no summary (errors only)");
  cache->add_flag("--overwrite", cache_options->overwrite, "replace an existing cache file");
  cache->callback([cache_options] { run_cache(*cache_options); });

  auto info_path = std::make_shared<std::string>();
  auto* info = cmd->add_subcommand("info", "check and describe a feature cache");
  info->add_option("cache", *info_path, "cache file")->required();
  info->callback([info_path] { run_info(*info_path); });

  auto objects_options = std::make_shared<ObjectsOptions>();
  auto* objects = cmd->add_subcommand("objects", "load and summarise the REVERIE BBox annotations");
  objects->add_option("--bbox", objects_options->bbox, "folder of <scan>_<viewpoint>.json files")->required();
  objects->add_option("--connectivity", objects_options->connectivity, "folder of connectivity files")
      ->required();
  objects->add_option("--min-count", objects_options->min_count, "vocabulary cut-off")->capture_default_str();
  objects->add_flag("--allow-missing", objects_options->allow_missing, "zeros for viewpoints without a file");
  objects->callback([objects_options] { run_objects(*objects_options); });
}

}  // namespace avln::cli
