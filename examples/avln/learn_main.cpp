// avln-learn: the commands that use a learned model (train, run, demo), linked with libtorch. avln
// hands these commands over to it; run directly, it behaves the same.
// Usage: avln-learn train follower --help   (the same as avln train follower --help)
#include "commands.hpp"
#include "run_command_line.hpp"

int main(int argc, char** argv) {
  CLI::App app{"avln-learn: the learned-model commands of avln (the others: avln --help)", "avln"};
  app.require_subcommand(1);
  avln::cli::add_train_command(app);
  avln::cli::add_run_command(app);
  avln::cli::add_demo_command(app);
  avln::cli::add_speaker_commands(app);
  return avln::cli::run_command_line(app, [&] { app.parse(argc, argv); });
}
