// The commands that use a learned model (train, run, demo) live in a second executable, avln-learn,
// the only one linked with libtorch; avln lists them in its help and hands them over with exec, so
// that every other command starts without loading libtorch (docs/design-notes.md).
// Usage: auto* cmd = avln::cli::add_learned_subcommand(app, "train");    // in avln-learn's commands
//        avln::cli::hand_over_learned_command(argc, argv);                // avln: no return for train
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <string_view>

namespace avln::cli {

struct LearnedCommand {
  std::string_view name;
  std::string_view description;
  // Whether the command is nothing without libtorch. The demo is not: a build without libtorch runs
  // it inside avln, baselines only.
  bool needs_libtorch;
};

inline constexpr std::array<LearnedCommand, 5> kLearnedCommands{{
    {"train", "train a learned policy", true},
    {"speaker", "score a trained speaker (BLEU-4)", true},
    {"speak", "write instructions for routes with a trained speaker (back-translation)", true},
    {"run", "run a trained follower on episodes and write official results", true},
    {"demo", "main job: baselines and evaluation on the embedded synthetic world", false},
}};

// The file name of the executable that holds the learned commands.
inline constexpr std::string_view kLearnExecutable = "avln-learn";

// Adds the named learned command (one of kLearnedCommands) with its description.
CLI::App* add_learned_subcommand(CLI::App& app, std::string_view name);

// avln with avln-learn built: lists the learned commands in the help under their own heading.
void list_learned_commands(CLI::App& app);
// When argv[1] names a learned command, replaces this process by avln-learn with the same arguments
// (found next to /proc/self/exe, else in PATH): its output and exit status are the command's own.
// Returns otherwise; throws avln::Error when avln-learn cannot be started.
void hand_over_learned_command(int argc, char** argv);

// avln built without libtorch: lists the learned commands that need it as not built; running one is
// a one-line error.
void add_unbuilt_learned_commands(CLI::App& app);

}  // namespace avln::cli
