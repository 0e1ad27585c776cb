#include "learned_commands.hpp"

#include <unistd.h>

#include <avln/graph/error.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace avln::cli {
namespace {

const LearnedCommand* find_learned(std::string_view name) {
  for (const auto& command : kLearnedCommands)
    if (command.name == name) return &command;
  return nullptr;
}

// Replaces this process by `program` (exec returns only on failure). Returns when there is no such
// file, so that the caller can look elsewhere; throws for any other failure.
void exec_if_present(const std::string& program, std::vector<char*> args, bool search_path) {
  args.front() = const_cast<char*>(program.c_str());
  if (search_path) {
    ::execvp(program.c_str(), args.data());
  } else {
    ::execv(program.c_str(), args.data());
  }
  if (errno != ENOENT && errno != ENOTDIR)
    throw avln::Error(program, std::string("avln ") + args[1],
                      std::string("cannot start: ") + std::strerror(errno));
}

}  // namespace

CLI::App* add_learned_subcommand(CLI::App& app, std::string_view name) {
  const auto* command = find_learned(name);
  return app.add_subcommand(std::string(name), command ? std::string(command->description) : "");
}

void list_learned_commands(CLI::App& app) {
  for (const auto& command : kLearnedCommands)
    add_learned_subcommand(app, command.name)
        ->group("Learned-model commands (run by avln-learn, with libtorch)");
}

void hand_over_learned_command(int argc, char** argv) {
  if (argc < 2 || !find_learned(argv[1])) return;
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  const std::string name(kLearnExecutable);
  std::error_code error;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) exec_if_present((self.parent_path() / name).string(), args, false);
  exec_if_present(name, args, true);
  throw avln::Error(name, std::string("avln ") + argv[1],
                    "not found next to " + (error ? std::string("avln") : self.string()) +
                        " nor in PATH (the learned commands need it; it is built with libtorch)");
}

void add_unbuilt_learned_commands(CLI::App& app) {
  for (const auto& command : kLearnedCommands) {
    if (!command.needs_libtorch) continue;
    auto* cmd = add_learned_subcommand(app, command.name)
                    ->group("Learned-model commands (not built: this build has no libtorch)");
    cmd->allow_extras();
    cmd->set_help_flag();
    cmd->callback([name = std::string(command.name)] {
      throw avln::Error("avln " + name, "",
                        "not built: this avln was configured without libtorch (-DAVLN_WITH_TORCH=OFF)");
    });
  }
}

}  // namespace avln::cli
