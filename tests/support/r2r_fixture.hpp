// Test/bench helper: R2R episodes and official-format result files read directly with simdjson
// (independent of Dataset, so the planners can be checked against the reference files on their own).
// Usage: auto episodes = avln::test::read_r2r_episodes(data_dir() / "R2R/R2R_val_seen.json");
#pragma once

#include <avln/detail/json.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/io.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace avln::test {

// One episode per instruction, "<path_id>_<j>", in file order.
inline std::vector<graph::Episode> read_r2r_episodes(const std::filesystem::path& file) {
  const std::string text = graph::read_text_file(file);
  const std::string src = file.string();
  simdjson::dom::parser parser;
  std::vector<graph::Episode> out;
  for (auto record : detail::array(detail::parse_json(parser, text, src), src, "top level")) {
    auto obj = detail::object(record, src, "record");
    graph::Episode base;
    base.path_id = detail::integer(detail::field(obj, "path_id", src, "record"), src, "path_id");
    base.scan = detail::string(detail::field(obj, "scan", src, "record"), src, "scan");
    base.heading = detail::number(detail::field(obj, "heading", src, "record"), src, "heading");
    for (auto vp : detail::array(detail::field(obj, "path", src, "record"), src, "path"))
      base.path.push_back(detail::string(vp, src, "path"));
    int j = 0;
    for (auto instruction :
         detail::array(detail::field(obj, "instructions", src, "record"), src, "instructions")) {
      graph::Episode ep = base;
      ep.instruction_index = j;
      ep.instr_id = std::to_string(base.path_id) + "_" + std::to_string(j++);
      ep.instruction = detail::string(instruction, src, "instruction");
      out.push_back(std::move(ep));
    }
  }
  return out;
}

// [{"instr_id": ..., "trajectory": [[viewpoint, heading, elevation], ...]}, ...] in file order.
inline std::vector<graph::EpisodeResult> read_results(const std::filesystem::path& file) {
  const std::string text = graph::read_text_file(file);
  const std::string src = file.string();
  simdjson::dom::parser parser;
  std::vector<graph::EpisodeResult> out;
  for (auto entry : detail::array(detail::parse_json(parser, text, src), src, "top level")) {
    auto obj = detail::object(entry, src, "entry");
    graph::EpisodeResult r;
    r.instr_id = detail::string(detail::field(obj, "instr_id", src, "entry"), src, "instr_id");
    for (auto pose : detail::array(detail::field(obj, "trajectory", src, r.instr_id), src, r.instr_id)) {
      auto p = detail::array(pose, src, r.instr_id);
      graph::TrajectoryEntry e;
      e.viewpoint = detail::string(p.at(0), src, r.instr_id);
      e.heading = detail::number(p.at(1), src, r.instr_id);
      e.elevation = detail::number(p.at(2), src, r.instr_id);
      r.trajectory.push_back(std::move(e));
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace avln::test
