// A file-size limit (`ulimit -f`, what a full disk looks like to a writer): every command whose output
// does not fit fails with a one-line error naming the file, exit 1, and leaves neither the output nor
// a temporary file behind. On the small synthetic world.
#include <gtest/gtest.h>

#include <algorithm>
#include <avln/graph/data/dataset.hpp>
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

// Runs an avln program with files limited to `kilobytes` (in 512-byte blocks for POSIX sh).
CliResult run_file_limited(const std::string& program, std::size_t kilobytes,
                           const std::vector<std::string>& args) {
  return run_cli_limited(program, "-f " + std::to_string(kilobytes * 2), args);
}

// The command failed in one line naming `output`, and `folder` holds nothing but `keep`.
void expect_refused_cleanly(const CliResult& r, const fs::path& output, const fs::path& folder,
                            const std::vector<std::string>& keep = {}) {
  EXPECT_EQ(r.exit_code, 1) << output << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("avln: error: " + output.string(), 0), 0u) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(output)) << output;
  for (const auto& entry : fs::directory_iterator(folder))
    EXPECT_NE(std::find(keep.begin(), keep.end(), entry.path().filename().string()), keep.end())
        << "left behind: " << entry.path();
}

TEST(FileSizeLimit, ResultsRoutesPerItemAndPicturesAreWrittenWholeOrNotAtAll) {
  const auto w = small_world();
  const auto connectivity = (w / "connectivity").string();
  const auto val = (w / "R2R" / "R2R_train.json").string();  // 24 episodes: results of several kilobytes
  const auto dir = temp_dir("file_size_limit");

  const auto results = dir / "results.json";
  expect_refused_cleanly(run_file_limited("avln", 1,
                                          {"baseline", "--agent", "shortest", "--connectivity", connectivity,
                                           "--episodes", val, "--out", results.string()}),
                         results, dir);

  const auto routes = dir / "routes.json";
  expect_refused_cleanly(
      run_file_limited("avln", 1,
                       {"routes", "sample", "--connectivity", connectivity, "--scans", "all", "--count",
                        "200", "--no-match", "--seed", "1", "--quiet", "--out", routes.string()}),
      routes, dir);

  // A results file that fits, then its per-item metrics that do not.
  const auto fits = run_cli({"baseline", "--agent", "shortest", "--connectivity", connectivity, "--episodes",
                             val, "--out", results.string()});
  ASSERT_EQ(fits.exit_code, 0) << fits.err;
  const auto per_item = dir / "per_item.json";
  expect_refused_cleanly(run_file_limited("avln", 1,
                                          {"eval", "--connectivity", connectivity, "--episodes", val,
                                           results.string(), "--per-item", per_item.string()}),
                         per_item, dir, {"results.json"});

  const auto instr_id = std::to_string(graph::Dataset::load(val).episodes().front().path_id) + "_0";
  for (const char* picture : {"plan.svg", "plan.png"}) {
    const auto out = dir / picture;
    expect_refused_cleanly(
        run_file_limited("avln", 1,
                         {"draw", "--connectivity", connectivity, "--episodes", val, "--results",
                          results.string(), "--instr-id", instr_id, "--out", out.string()}),
        out, dir, {"results.json"});
  }
}

#ifdef AVLN_TEST_POLICY_COMMANDS
TEST(FileSizeLimit, ATrainingCheckpointThatDoesNotFitLeavesNoTemporaryFile) {
  const auto w = small_world();
  const auto dir = temp_dir("file_size_limit_train");
  const auto run = dir / "run";
  const auto r =
      run_file_limited("avln-learn", 64,
                       {"train", "follower", "--data", w.string(), "--train",
                        (w / "R2R" / "R2R_train.json").string(), "--out", run.string(), "--iters", "2",
                        "--batch", "2", "--hidden", "16", "--object-min-count", "1", "--threads", "1"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(r.err.rfind("avln: error: " + run.string(), 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const auto& entry : fs::directory_iterator(run)) {
    const auto name = entry.path().filename().string();
    EXPECT_EQ(name.find(".tmp"), std::string::npos) << "left behind: " << entry.path();
    EXPECT_NE(name, "checkpoint.pt") << "a checkpoint that cannot fit was written";
  }
}
#endif

}  // namespace
}  // namespace avln::test
