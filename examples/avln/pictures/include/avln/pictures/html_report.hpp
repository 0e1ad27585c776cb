// A static HTML report (`avln report`): the metrics of several results files side by side and a
// browsable, filterable list of their episodes (by outcome, scan and text), each with its episode
// plans (episode_plan.hpp) as SVG files beside the page. No server and no network: the page's CSS and
// script are inline, the pictures are relative links.
// Usage: avln::pictures::write_report({.scans = scans, .episodes = eps, .runs = runs}, "out/report");
//        // out/report/index.html, out/report/pictures/<run>/<instr_id>.svg
#pragma once

#include <avln/evaluation/evaluator.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/scan_set.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace avln::pictures {

struct ReportRun {
  std::string name{};  // column and caption
  std::filesystem::path file{};
  std::vector<graph::EpisodeResult> results{};
  evaluation::Evaluation evaluation{};  // of `results` by the report's evaluator
};

struct ReportInput {
  const graph::ScanSet& scans;
  std::vector<graph::Episode> episodes;  // the listed episodes, in order (each scored in every run)
  std::vector<ReportRun> runs;
  std::string subtitle;  // a line under the title (the episodes file, the id rules)
  std::function<void(std::size_t episodes_done)> on_episode = {};  // after each episode's pictures
};

// Writes DIR/index.html and one SVG per run and episode under DIR/pictures/<run index>/ (the folder
// is created; existing files are replaced). Throws avln::Error naming a file that cannot be written.
void write_report(const ReportInput& input, const std::filesystem::path& dir);

}  // namespace avln::pictures
