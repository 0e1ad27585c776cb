// avln without libtorch: the help lists every command, the torch-free executable neither links nor
// loads libtorch (ldd, LD_DEBUG=libs), and the learned commands reach avln-learn with their output,
// exit status and one-line errors intact (or, without libtorch, say that they are not built).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "cli_runner.hpp"
#include "small_world.hpp"
#include "test_data.hpp"

namespace avln::test {
namespace {

// A libtorch library named in ldd's or the dynamic loader's output (libtorch*.so, libc10*.so).
bool mentions_libtorch(const std::string& text) {
  return text.find("libtorch") != std::string::npos || text.find("libc10") != std::string::npos;
}

TEST(DispatchCli, HelpListsEveryCommand) {
  const auto r = run_cli({"--help"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* command : {"graph", "routes", "baseline", "eval", "synth", "observations", "draw", "plot",
                              "report", "train", "run", "demo"})
    EXPECT_NE(r.out.find("\n  " + std::string(command) + " "), std::string::npos) << command << "\n" << r.out;
}

TEST(DispatchCli, AvlnDoesNotLinkLibtorch) {
  const auto avln = run_process({"ldd", cli_program("avln").string()});
  ASSERT_EQ(avln.exit_code, 0) << avln.err;
  EXPECT_NE(avln.out.find("libavln_graph"), std::string::npos) << avln.out;
  EXPECT_FALSE(mentions_libtorch(avln.out)) << avln.out;
#ifdef AVLN_TEST_POLICY_COMMANDS
  const auto learn = run_process({"ldd", cli_program("avln-learn").string()});
  ASSERT_EQ(learn.exit_code, 0) << learn.err;
  EXPECT_TRUE(mentions_libtorch(learn.out)) << learn.out;
#endif
}

// The loader's own record of what it loaded: eval (and --help) run without libtorch in the process.
TEST(DispatchCli, EvalLoadsNoLibtorch) {
  const auto w = small_world();
  const auto dir = temp_dir("dispatch-cli-eval");
  const auto episodes = (w / "R2R" / "R2R_val_seen.json").string();
  const auto results = (dir / "random.json").string();
  ASSERT_EQ(run_cli({"baseline", "--agent", "random", "--connectivity", (w / "connectivity").string(),
                     "--episodes", episodes, "--out", results})
                .exit_code,
            0);
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"eval", "--connectivity", (w / "connectivity").string(), "--episodes", episodes, results},
           {"--help"}}) {
    const auto r = run_cli(args, {"LD_DEBUG=libs"});
    ASSERT_EQ(r.exit_code, 0) << args[0] << ": " << r.err;
    EXPECT_NE(r.err.find("calling init: "), std::string::npos) << "LD_DEBUG has no effect: " << r.err;
    EXPECT_NE(r.err.find("libavln_graph"), std::string::npos) << r.err;
    EXPECT_FALSE(mentions_libtorch(r.err)) << args[0] << " loaded libtorch";
  }
}

#ifdef AVLN_TEST_POLICY_COMMANDS
TEST(DispatchCli, LearnedCommandsRunInAvlnLearn) {
  const auto r = run_cli({"train", "follower", "--help"}, {"LD_DEBUG=libs"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Usage: avln train follower [OPTIONS]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--feedback"), std::string::npos) << r.out;
  EXPECT_TRUE(mentions_libtorch(r.err));
  const auto run = run_cli({"run", "--help"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("--checkpoint"), std::string::npos) << run.out;
  EXPECT_EQ(run.out, run_process({cli_program("avln-learn").string(), "run", "--help"}).out);
}

TEST(DispatchCli, ExitStatusAndErrorsPassThrough) {
  // A parse error keeps CLI11's status; a bad input is the one-line error with status 1.
  const std::vector<std::string> incomplete{"train", "follower", "--data", "x"};
  auto direct = incomplete;
  direct.insert(direct.begin(), cli_program("avln-learn").string());
  const auto a = run_cli(incomplete), b = run_process(direct);
  EXPECT_NE(a.exit_code, 0);
  EXPECT_EQ(a.exit_code, b.exit_code);
  EXPECT_EQ(a.err, b.err);
  const auto missing = run_cli({"demo", "--world", "/nonexistent/world"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.err, "avln: error: /nonexistent/world: --world: folder not found\n");
}

TEST(DispatchCli, MissingAvlnLearnIsOneLineError) {
  // avln alone in a folder, and no avln-learn in PATH.
  const auto dir = temp_dir("dispatch-cli-alone");
  std::filesystem::copy_file(cli_program("avln"), dir / "avln");
  const auto r = run_process({(dir / "avln").string(), "train", "follower"}, {"PATH=" + dir.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "avln: error: avln-learn: avln train: not found next to " + (dir / "avln").string() +
                       " nor in PATH (the learned commands need it; it is built with libtorch)\n");
  const auto help = run_process({(dir / "avln").string(), "--help"});
  EXPECT_EQ(help.exit_code, 0) << help.err;
}
#else
TEST(DispatchCli, LearnedCommandsSayTheyAreNotBuilt) {
  for (const char* command : {"train", "run"}) {
    const auto r = run_cli({command, "follower", "--data", "x"});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "avln: error: avln " + std::string(command) +
                         ": not built: this avln was configured without libtorch (-DAVLN_WITH_TORCH=OFF)\n");
  }
  const auto help = run_cli({"--help"});
  EXPECT_NE(help.out.find("not built: this build has no libtorch"), std::string::npos) << help.out;
}
#endif

}  // namespace
}  // namespace avln::test
