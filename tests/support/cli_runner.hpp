// Runs the avln programs (or any program) for CLI tests and captures the exit code, stdout and stderr.
// Usage: auto r = avln::test::run_cli({"graph", "stats", "--connectivity", dir}); EXPECT_EQ(r.exit_code, 0);
//        auto l = avln::test::run_process({"ldd", avln::test::cli_program("avln").string()});
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace avln::test {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

// A program of this build tree's examples/avln folder: "avln" or "avln-learn".
std::filesystem::path cli_program(const std::string& name);
// Runs command[0] (a path, or a name looked up in PATH) with the other entries as arguments, each
// shell-quoted; `environment` entries ("NAME=value") are added to its environment.
CliResult run_process(const std::vector<std::string>& command,
                      const std::vector<std::string>& environment = {});
// The avln program of this build tree with these arguments.
CliResult run_cli(const std::vector<std::string>& args, const std::vector<std::string>& environment = {});
// The program `name` ("avln" or "avln-learn") of this build tree under a shell resource limit, `limit`
// being the arguments of sh's ulimit (e.g. "-v 1048576": 1 GB of address space; "-f 2": 1 KB files).
CliResult run_cli_limited(const std::string& name, const std::string& limit,
                          const std::vector<std::string>& args);

}  // namespace avln::test
