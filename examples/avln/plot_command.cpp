// `avln plot`: training curves of one or more runs' log.jsonl (loss, validation SR and SPL over
// iterations) as SVG or PNG (examples/avln/pictures/include/avln/pictures/training_curves.hpp).
#include <avln/pictures/picture_file.hpp>
#include <avln/pictures/training_curves.hpp>
#include <cstdio>
#include <map>
#include <memory>

#include "commands.hpp"
#include "output_path.hpp"

namespace avln::cli {
namespace {

struct PlotOptions {
  std::vector<std::string> logs;
  std::string out;
  bool overwrite = false;
};

void run_plot(const PlotOptions& o) {
  pictures::picture_format(o.out, "--out");
  refuse_existing_output(o.out, o.overwrite, "--out");
  std::vector<pictures::TrainingLog> logs;
  for (const auto& file : o.logs) logs.push_back(pictures::read_training_log(file));
  // Two runs of the same folder name (RUN/steps-1 of two curricula) get their parent folder's name too.
  std::map<std::string, int> uses;
  for (const auto& log : logs) ++uses[log.name];
  for (auto& log : logs)
    if (uses[log.name] > 1) {
      const auto parent = log.file.parent_path().parent_path().filename().string();
      if (!parent.empty()) log.name = parent + "/" + log.name;
    }
  pictures::write_picture(pictures::training_curves(logs), o.out);
  std::printf("%s: %zu run(s)\n", o.out.c_str(), logs.size());
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto o = std::make_shared<PlotOptions>();
  auto* cmd = app.add_subcommand("plot", "plot training logs: loss, validation SR and SPL over iterations");
  cmd->add_option("logs", o->logs, "RUN/log.jsonl files (or RUN folders); several are overlaid")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--out", o->out, "the picture: .svg, or .png (cairo)")->required();
  cmd->add_flag("--overwrite", o->overwrite, "replace an existing output");
  cmd->callback([o] { run_plot(*o); });
}

}  // namespace avln::cli
