// The static HTML report (html_report.hpp).
#include <fmt/format.h>

#include <algorithm>
#include <avln/evaluation/report.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/io.hpp>
#include <avln/pictures/episode_plan.hpp>
#include <avln/pictures/html_report.hpp>
#include <avln/pictures/svg.hpp>
#include <cctype>
#include <set>
#include <system_error>
#include <unordered_map>

#include "report_assets.hpp"

namespace avln::pictures {
namespace {

std::string file_name(const std::string& instr_id) {
  std::string out = instr_id;
  for (auto& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  return out + ".svg";
}

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_rate(std::string_view name) {
  return name == "success_rate" || name == "oracle_success_rate" || name == "spl" || name == "ndtw" ||
         name == "sdtw" || name == "cls";
}

void metrics_table(std::string& html, const ReportInput& input) {
  html += "<table id=\"metrics\">\n<thead><tr><th>metric</th>";
  for (const auto& run : input.runs) html += fmt::format("<th>{}</th>", xml_escape(run.name));
  html += "</tr></thead>\n<tbody>\n<tr><td>episodes scored</td>";
  for (const auto& run : input.runs) html += fmt::format("<td>{}</td>", run.evaluation.summary.num_scored);
  html += "</tr>\n";
  for (const auto& field : evaluation::summary_fields()) {
    html += fmt::format("<tr><td>{}</td>", xml_escape(field.label));
    for (const auto& run : input.runs) {
      const double v = run.evaluation.summary.*field.value;
      html +=
          is_rate(field.name) ? fmt::format("<td>{:.2f} %</td>", 100 * v) : fmt::format("<td>{:.3f}</td>", v);
    }
    html += "</tr>\n";
  }
  html += "</tbody>\n</table>\n";
}

void filters(std::string& html, const ReportInput& input) {
  html +=
      "<div id=\"filters\">\n<label>outcome <select id=\"outcome\">\n<option value=\"all\">all</option>\n";
  if (input.runs.size() > 1) {
    html += "<option value=\"all-success\">success in every run</option>\n";
    html += "<option value=\"all-failure\">failure in every run</option>\n";
  }
  for (std::size_t r = 0; r < input.runs.size(); ++r) {
    const auto name = xml_escape(input.runs[r].name);
    html += fmt::format("<option value=\"success:{0}\">success: {1}</option>\n", r, name);
    html += fmt::format("<option value=\"failure:{0}\">failure: {1}</option>\n", r, name);
  }
  html += "</select></label>\n<label>scan <select id=\"scan\">\n<option value=\"\">all scans</option>\n";
  std::set<std::string> scans;
  for (const auto& e : input.episodes) scans.insert(e.scan);
  for (const auto& s : scans) html += fmt::format("<option value=\"{0}\">{0}</option>\n", xml_escape(s));
  html +=
      "</select></label>\n<label>text <input id=\"search\" type=\"search\" "
      "placeholder=\"words of the instruction or the instr_id\"></label>\n<span "
      "id=\"count\"></span>\n</div>\n";
}

}  // namespace

void write_report(const ReportInput& input, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "pictures", ec);
  if (ec) throw avln::Error(dir.string(), "--out", "cannot create the folder: " + ec.message());

  // Per run: the first trajectory and the metrics of every listed id.
  std::vector<std::unordered_map<std::string, const graph::Trajectory*>> trajectories(input.runs.size());
  std::vector<std::unordered_map<std::string, const evaluation::EpisodeMetrics*>> metrics(input.runs.size());
  for (std::size_t r = 0; r < input.runs.size(); ++r) {
    for (const auto& result : input.runs[r].results)
      trajectories[r].emplace(result.instr_id, &result.trajectory);
    for (const auto& m : input.runs[r].evaluation.episodes) metrics[r].emplace(m.instr_id, &m);
  }

  std::string html =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>avln report</title>\n<style>";
  html += report_assets::kStyle;
  html += "</style>\n</head>\n<body>\n<h1>avln report</h1>\n";
  html += fmt::format("<p class=\"subtitle\">{}</p>\n", xml_escape(input.subtitle));
  metrics_table(html, input);
  filters(html, input);
  html += "<div id=\"episodes\">\n";
  for (std::size_t r = 0; r < input.runs.size(); ++r)
    std::filesystem::create_directories(dir / "pictures" / std::to_string(r));
  for (std::size_t i = 0; i < input.episodes.size(); ++i) {
    const auto& episode = input.episodes[i];
    const auto& scan = input.scans.scan(episode.scan);
    std::string outcomes, badges, figures;
    for (std::size_t r = 0; r < input.runs.size(); ++r) {
      const auto& run = input.runs[r];
      const auto m = metrics[r].find(episode.instr_id);
      const auto t = trajectories[r].find(episode.instr_id);
      if (m == metrics[r].end() || t == trajectories[r].end())
        throw avln::Error(run.file.string(), "instr_id " + episode.instr_id, "episode not scored");
      const bool success = m->second->success;
      outcomes += success ? '1' : '0';
      badges += fmt::format("<span class=\"badge {}\">{}: {}, NE {:.2f} m, SPL {:.2f}</span>",
                            success ? "success" : "failure", xml_escape(run.name),
                            success ? "success" : "failure", m->second->ne, m->second->spl);
      const auto picture = episode_plan(scan, episode,
                                        {.trajectory = t->second,
                                         .trajectory_label = run.name,
                                         .source = run.file.string(),
                                         .paths = &input.scans.paths(episode.scan)});
      const auto relative =
          std::filesystem::path("pictures") / std::to_string(r) / file_name(episode.instr_id);
      graph::write_text_file_atomic(dir / relative, to_svg(picture));
      figures += fmt::format(
          "<figure><img data-src=\"{}\" alt=\"plan of {} ({})\"><figcaption>{}</figcaption></figure>",
          relative.generic_string(), xml_escape(episode.instr_id), xml_escape(run.name),
          xml_escape(run.name));
    }
    html += fmt::format(
        "<article class=\"episode\" data-scan=\"{}\" data-outcomes=\"{}\" data-text=\"{}\">\n"
        "<h3>{} <small>scan {}</small></h3>\n<div>{}</div>\n<p class=\"instruction\">{}</p>\n"
        "<div class=\"pictures\">{}</div>\n</article>\n",
        xml_escape(episode.scan), outcomes,
        xml_escape(lower(episode.instr_id + " " + episode.scan + " " + episode.instruction)),
        xml_escape(episode.instr_id), xml_escape(episode.scan), badges,
        xml_escape(episode.instruction.empty() ? "(no instruction)" : episode.instruction), figures);
    if (input.on_episode) input.on_episode(i + 1);
  }
  html += "</div>\n<button id=\"more\" type=\"button\">show more</button>\n<script>";
  html += report_assets::kScript;
  html += "</script>\n</body>\n</html>\n";
  graph::write_text_file_atomic(dir / "index.html", html);
}

}  // namespace avln::pictures
