// The avln command-line program: each sub-command registers itself on the CLI11 app.
// Usage: add_graph_command(app);  // in main.cpp, one call per command file
#pragma once

#include <CLI/CLI.hpp>

namespace avln::cli {

// Each lives in <name>_command.cpp. A command's callback throws avln::Error on bad input; main prints
// the one-line message and exits 1.
void add_graph_command(CLI::App& app);
void add_routes_command(CLI::App& app);
void add_baseline_command(CLI::App& app);
// Learned policies (built with AVLN_WITH_TORCH).
void add_train_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_synth_command(CLI::App& app);
void add_observations_command(CLI::App& app);

}  // namespace avln::cli
