#include "cli_runner.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "test_data.hpp"

namespace avln::test {
namespace {

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::filesystem::path cli_program(const std::string& name) {
  return std::filesystem::path(AVLN_BINARY_DIR) / "examples" / "avln" / name;
}

CliResult run_process(const std::vector<std::string>& command, const std::vector<std::string>& environment) {
  static std::atomic<int> counter{0};
  const auto dir = temp_dir("cli-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::string line = environment.empty() ? "" : "env";
  for (const auto& variable : environment) line += " " + quote(variable);
  for (const auto& a : command) line += (line.empty() ? "" : " ") + quote(a);
  line += " > " + quote((dir / "out").string()) + " 2> " + quote((dir / "err").string()) + " < /dev/null";
  const int status = std::system(line.c_str());
  CliResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

CliResult run_cli(const std::vector<std::string>& args, const std::vector<std::string>& environment) {
  std::vector<std::string> command{cli_program("avln").string()};
  command.insert(command.end(), args.begin(), args.end());
  return run_process(command, environment);
}

CliResult run_cli_limited(const std::string& name, const std::string& limit,
                          const std::vector<std::string>& args) {
  std::vector<std::string> command{"sh", "-c", "ulimit " + limit + " && exec \"$0\" \"$@\"",
                                   cli_program(name).string()};
  command.insert(command.end(), args.begin(), args.end());
  return run_process(command);
}

}  // namespace avln::test
