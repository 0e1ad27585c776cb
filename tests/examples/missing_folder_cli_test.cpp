// Every command with --connectivity names a missing folder as missing (not the first file it would
// have read inside it), in one line with exit status 1.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

TEST(MissingFolderCli, ConnectivityFolderIsNamedMissing) {
  const auto w = small_world();
  const std::string missing = (temp_dir("missing-folder-cli") / "no_such_folder").string();
  const std::string episodes = (w / "R2R" / "R2R_val_seen.json").string();
  const std::string out = (temp_dir("missing-folder-cli-out") / "out.json").string();
  const std::vector<std::vector<std::string>> commands{
      {"graph", "stats", "--connectivity", missing},
      {"graph", "stats", "--connectivity", missing, "--scans", "scan_a"},
      {"eval", "--connectivity", missing, "--episodes", episodes, out},
      {"baseline", "--agent", "stop", "--connectivity", missing, "--episodes", episodes, "--out", out},
      {"routes", "sample", "--connectivity", missing, "--scans", episodes, "--count", "5", "--out", out},
      {"routes", "sample", "--connectivity", missing, "--out", out},
      {"observations", "objects", "--bbox", (w / "BBox").string(), "--connectivity", missing},
  };
  for (const auto& args : commands) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << args[0];
    EXPECT_EQ(r.err, "avln: error: " + missing + ": --connectivity: folder not found\n") << args[0];
  }
  // A file where a folder belongs.
  const auto r = run_cli({"graph", "stats", "--connectivity", episodes});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: " + episodes + ": --connectivity: not a folder\n");
}

}  // namespace
}  // namespace avln::test
