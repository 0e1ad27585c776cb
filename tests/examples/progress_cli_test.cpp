// The progress display of the long commands: log lines on stderr when it is not a terminal, one line
// rewritten in place on a terminal (a real pseudo-terminal), nothing with --quiet.
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <avln/graph/io.hpp>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

std::vector<std::string> sample_args(const std::filesystem::path& out) {
  return {"routes",  "sample",    "--connectivity", (small_world() / "connectivity").string(),
          "--count", "40",        "--seed",         "2",
          "--out",   out.string()};
}

// Runs avln with `args` on a pseudo-terminal; returns what it wrote there (stdout and stderr).
std::string run_on_terminal(const std::vector<std::string>& args, int& exit_code) {
  int master = -1;
  const pid_t pid = ::forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    const std::string program = cli_program("avln").string();
    std::vector<char*> argv{const_cast<char*>(program.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = ::read(master, buffer, sizeof buffer)) > 0;)
    out.append(buffer, static_cast<std::size_t>(n));
  ::close(master);
  int status = 0;
  ::waitpid(pid, &status, 0);
  exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return out;
}

TEST(ProgressCli, RoutesSampleLogsProgressWhenNotATerminal) {
  const auto dir = temp_dir("progress_cli_log");
  const auto r = run_cli(sample_args(dir / "routes.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("scan steps "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("  40 routes\n"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("wrote 40 routes"), std::string::npos) << r.out;
}

TEST(ProgressCli, RoutesSampleRewritesOneLineOnATerminal) {
  const auto dir = temp_dir("progress_cli_terminal");
  int code = -1;
  const auto text = run_on_terminal(sample_args(dir / "routes.json"), code);
  ASSERT_EQ(code, 0) << text;
  EXPECT_NE(text.find("\r\033[2Kscan steps "), std::string::npos) << text;
  EXPECT_NE(text.find("wrote 40 routes"), std::string::npos) << text;
}

TEST(ProgressCli, QuietCommandsPrintNothing) {
  const auto dir = temp_dir("progress_cli_quiet");
  auto args = sample_args(dir / "routes.json");
  args.push_back("--quiet");
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(std::filesystem::exists(dir / "routes.json"));

  const auto w = small_world();
  const auto b = run_cli({"baseline", "--agent", "shortest", "--connectivity", (w / "connectivity").string(),
                          "--episodes", (w / "R2R" / "R2R_val_seen.json").string(), "--out",
                          (dir / "shortest.json").string()});
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto report = run_cli({"report", "--connectivity", (w / "connectivity").string(), "--episodes",
                               (w / "R2R" / "R2R_val_seen.json").string(), (dir / "shortest.json").string(),
                               "--out", (dir / "page").string(), "--quiet"});
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_EQ(report.out, "");
  EXPECT_EQ(report.err, "");
  EXPECT_TRUE(std::filesystem::exists(dir / "page" / "index.html"));
  const auto loud = run_cli({"report", "--connectivity", (w / "connectivity").string(), "--episodes",
                             (w / "R2R" / "R2R_val_seen.json").string(), (dir / "shortest.json").string(),
                             "--out", (dir / "page2").string()});
  EXPECT_NE(loud.err.find("episodes "), std::string::npos) << loud.err;
}

}  // namespace
}  // namespace avln::test
