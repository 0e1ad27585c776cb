// Inputs far beyond the real ones (docs/conventions.md "Input sizes"): each is handled within an
// address-space limit proportional to its size (the command runs under `ulimit -v`), or refused with a
// one-line error and exit 1. On the small synthetic world, without the real data.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/features/feature_tsv.hpp>
#include <avln/graph/io.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "small_follower.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

namespace fs = std::filesystem;

// ASan and TSan reserve terabytes of address space (shadow memory) when a process starts, so no
// sanitized program starts under `ulimit -v`: the sanitizer builds skip the tests that set it
// (docs/sanitizers.md).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerReservesAddressSpace = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitizerReservesAddressSpace = true;
#else
constexpr bool kSanitizerReservesAddressSpace = false;
#endif
#else
constexpr bool kSanitizerReservesAddressSpace = false;
#endif
constexpr const char* kSanitizerSkip =
    "sanitizer build: ASan / TSan reserve terabytes of address space, so no program starts under ulimit -v";

// Runs an avln program under an address-space limit of `megabytes`.
CliResult run_limited(const std::string& program, std::size_t megabytes,
                      const std::vector<std::string>& args) {
  return run_cli_limited(program, "-v " + std::to_string(megabytes * 1024), args);
}

void expect_one_line_error(const CliResult& r, const std::string& message) {
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("avln: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// The small world's first validation episode.
graph::Episode first_episode() {
  return graph::Dataset::load(small_world() / "R2R" / "R2R_val_unseen.json").episodes().front();
}

std::string episodes_json(const graph::Episode& e, const std::string& instruction) {
  std::string path;
  for (const auto& v : e.path) path += (path.empty() ? "\"" : ", \"") + v + "\"";
  return "[{\"distance\": 1.0, \"scan\": \"" + e.scan + "\", \"path_id\": " + std::to_string(e.path_id) +
         ", \"path\": [" + path + "], \"heading\": 0.0, \"instructions\": [\"" + instruction + "\"]}]";
}

// 48 MB of results: one trajectory of 10^6 entries, back and forth along the path's first edge.
TEST(InputLimits, AResultsTrajectoryOfAMillionEntriesIsScoredInProportionalMemory) {
  if (kSanitizerReservesAddressSpace) GTEST_SKIP() << kSanitizerSkip;
  const auto dir = temp_dir("limits_trajectory");
  const auto e = first_episode();
  write_file(dir / "episodes.json", episodes_json(e, "walk ahead"));
  std::string results = "[{\"instr_id\": \"" + std::to_string(e.path_id) + "_0\", \"trajectory\": [";
  results.reserve(50'000'000);
  for (int i = 0; i < 1'000'000; ++i) {
    results += i ? ", [\"" : "[\"";
    results += e.path[static_cast<std::size_t>(i % 2)];
    results += "\", 0.0, 0.0]";
  }
  results += "]}]";
  write_file(dir / "results.json", results);
  const auto r = run_limited(
      "avln", 1536,
      {"eval", "--connectivity", (small_world() / "connectivity").string(), "--episodes",
       (dir / "episodes.json").string(), (dir / "results.json").string(), "--variant", "envdrop", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"length\": "), std::string::npos) << r.out;
}

#ifdef AVLN_TEST_POLICY_COMMANDS
// A 5 MB instruction: tokenised in full, encoded up to the follower's instruction length.
TEST(InputLimits, AnInstructionOfAMillionWordsIsRunInProportionalMemory) {
  if (kSanitizerReservesAddressSpace) GTEST_SKIP() << kSanitizerSkip;
  const auto dir = temp_dir("limits_instruction");
  std::string words;
  words.reserve(5'000'000);
  for (int i = 0; i < 1'000'000; ++i) words += i ? " walk" : "walk";
  write_file(dir / "episodes.json", episodes_json(first_episode(), words));
  const auto r = run_limited("avln-learn", 3072,
                             {"run", "--checkpoint", small_follower_checkpoint().string(), "--data",
                              small_world().string(), "--episodes", (dir / "episodes.json").string(), "--out",
                              (dir / "results.json").string(), "--threads", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "results.json"));
}
#endif

// 77 MB of REVERIE annotations for one viewpoint: 10^6 objects.
TEST(InputLimits, ABBoxFileOfAMillionObjectsLoadsInProportionalMemory) {
  if (kSanitizerReservesAddressSpace) GTEST_SKIP() << kSanitizerSkip;
  const auto dir = temp_dir("limits_bbox");
  const auto e = first_episode();
  fs::create_directories(dir / "connectivity");
  fs::create_directories(dir / "BBox");
  fs::copy_file(small_world() / "connectivity" / (e.scan + "_connectivity.json"),
                dir / "connectivity" / (e.scan + "_connectivity.json"));
  std::string objects = "{\"" + e.path.front() + "\": {";
  objects.reserve(80'000'000);
  for (int i = 0; i < 1'000'000; ++i) {
    if (i) objects += ", ";
    objects.append("\"").append(std::to_string(i)).append("\": {\"name\": \"chair\", \"visible_pos\": [");
    objects.append(std::to_string(i % 36)).append("], \"bbox2d\": [[0, 0, 10, 10]]}");
  }
  objects += "}}";
  write_file(dir / "BBox" / (e.scan + "_" + e.path.front() + ".json"), objects);
  const auto r = run_limited("avln", 2048,
                             {"observations", "objects", "--bbox", (dir / "BBox").string(), "--connectivity",
                              (dir / "connectivity").string(), "--allow-missing"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("vocabulary 1 words"), std::string::npos) << r.out;
}

// A connectivity file of n viewpoints holds 2 n^2 flags; one that claims 10^5 viewpoints with short rows
// is refused at its first row, without building anything of size n^2.
TEST(InputLimits, AConnectivityFileOfAHundredThousandViewpointsIsRefusedAtItsFirstShortRow) {
  if (kSanitizerReservesAddressSpace) GTEST_SKIP() << kSanitizerSkip;
  const auto dir = temp_dir("limits_connectivity");
  std::string json = "[";
  json.reserve(20'000'000);
  for (int i = 0; i < 100'000; ++i) {
    if (i) json += ", ";
    json += "{\"image_id\": \"v" + std::to_string(i) + "\", \"pose\": [1, 0, 0, " + std::to_string(i) +
            ", 0, 1, 0, 0, 0, 0, 1, 1.5, 0, 0, 0, 1], \"included\": true, \"visible\": [false], "
            "\"unobstructed\": [false], \"height\": 1.5}";
  }
  json += "]";
  write_file(dir / "connectivity" / "big_connectivity.json", json);
  expect_one_line_error(
      run_limited("avln", 1024, {"graph", "stats", "--connectivity", (dir / "connectivity").string()}),
      "big_connectivity.json: viewpoint v0: unobstructed: has 1 entries, expected 100000");
}

// Feature rows one float short or long: refused with the line and the viewpoint, no cache written.
TEST(InputLimits, FeatureTsvRowsOfTheWrongSizeAreRefused) {
  const auto dir = temp_dir("limits_tsv");
  constexpr std::size_t kDim = 8;
  for (const std::size_t floats : {36 * kDim - 1, 36 * kDim + 1}) {
    const std::vector<float> good(36 * kDim, 0.5f), bad(floats, 0.5f);
    const std::string tsv =
        graph::format_feature_row("scan", "vp_a", good) + graph::format_feature_row("scan", "vp_b", bad);
    write_file(dir / "features.tsv", tsv);
    const auto r =
        run_cli({"observations", "cache", (dir / "features.tsv").string(), (dir / "cache.bin").string(),
                 "--dim", std::to_string(kDim), "--overwrite", "--quiet"});
    expect_one_line_error(r, "features.tsv: line 2 viewpoint vp_b: features decode to");
    EXPECT_FALSE(fs::exists(dir / "cache.bin")) << floats;
  }
}

}  // namespace
}  // namespace avln::test
