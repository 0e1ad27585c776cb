// The command-line programs avln and avln-learn: each sub-command registers itself on the CLI11 app.
// Usage: add_graph_command(app);  // in main.cpp (avln) or learn_main.cpp (avln-learn), one per file
#pragma once

#include <CLI/CLI.hpp>

namespace avln::cli {

// Each lives in <name>_command.cpp. A command's callback throws avln::Error on bad input; main prints
// the one-line message and exits 1.
// avln (no libtorch):
void add_graph_command(CLI::App& app);
void add_routes_command(CLI::App& app);
void add_baseline_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_observations_command(CLI::App& app);
void add_draw_command(CLI::App& app);
void add_plot_command(CLI::App& app);
void add_report_command(CLI::App& app);
// avln-learn (libtorch); the demo is in avln when libtorch is not built, then without the follower.
void add_train_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_demo_command(CLI::App& app);
// speaker_command.cpp: `avln speaker bleu`, `avln speak`, and `avln train speaker` (under train).
void add_speaker_commands(CLI::App& app);
void add_train_speaker_command(CLI::App& train);

}  // namespace avln::cli
