// Runs the avln program for CLI tests and captures its exit code, stdout and stderr.
// Usage: auto r = avln::test::run_cli({"graph", "stats", "--connectivity", dir}); EXPECT_EQ(r.exit_code, 0);
#pragma once

#include <string>
#include <vector>

namespace avln::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// Arguments are shell-quoted; the program is the avln binary of this build tree.
CliResult run_cli(const std::vector<std::string>& args);

}  // namespace avln::test
