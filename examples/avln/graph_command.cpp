#include "commands.hpp"

namespace avln::cli {
void add_graph_command(CLI::App& app) { app.add_subcommand("graph", "navigation graph tools (stats)"); }
}  // namespace avln::cli
