// avln: graph statistics, evaluation, baseline agents, synthetic worlds, route sampling, pictures and
// reports; the learned commands (train, run, demo) are handed over to avln-learn, so that avln itself
// never loads libtorch.
// Usage: avln --help
#include "commands.hpp"
#include "learned_commands.hpp"
#include "process_heap.hpp"
#include "run_command_line.hpp"

int main(int argc, char** argv) {
  avln::cli::prepare_process_heap();
  CLI::App app{"avln: vision-language navigation on navigation graphs", "avln"};
  app.require_subcommand(1);
  avln::cli::add_graph_command(app);
  avln::cli::add_routes_command(app);
  avln::cli::add_baseline_command(app);
  avln::cli::add_eval_command(app);
  avln::cli::add_synth_command(app);
  avln::cli::add_observations_command(app);
  avln::cli::add_draw_command(app);
  avln::cli::add_plot_command(app);
  avln::cli::add_report_command(app);
#ifdef AVLN_WITH_LEARN_EXECUTABLE
  avln::cli::list_learned_commands(app);
#else
  avln::cli::add_demo_command(app);
  avln::cli::add_unbuilt_learned_commands(app);
#endif
  return avln::cli::run_command_line(app, [&] {
#ifdef AVLN_WITH_LEARN_EXECUTABLE
    avln::cli::hand_over_learned_command(argc, argv);
#endif
    app.parse(argc, argv);
  });
}
