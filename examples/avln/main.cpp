// avln: graph statistics, evaluation, baseline agents, synthetic worlds, route sampling.
// Usage: avln --help
#include <avln/graph/error.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"avln: vision-language navigation on navigation graphs"};
  app.require_subcommand(1);
  avln::cli::add_graph_command(app);
  avln::cli::add_routes_command(app);
  avln::cli::add_baseline_command(app);
#ifdef AVLN_WITH_POLICY
  avln::cli::add_train_command(app);
  avln::cli::add_run_command(app);
#endif
  avln::cli::add_demo_command(app);
  avln::cli::add_eval_command(app);
  avln::cli::add_synth_command(app);
  avln::cli::add_observations_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "avln: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
