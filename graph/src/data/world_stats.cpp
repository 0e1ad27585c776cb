#include <algorithm>
#include <avln/detail/json.hpp>
#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/tokenizer.hpp>
#include <avln/graph/data/world_stats.hpp>
#include <avln/graph/io.hpp>
#include <avln/graph/quantile.hpp>
#include <avln/graph/scan_set.hpp>
#include <set>

namespace avln::graph {
namespace {

double mean(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

SplitStats read_split(const std::filesystem::path& file, const std::string& split,
                      std::set<std::string>& vocabulary) {
  const Dataset data = Dataset::load(file);
  SplitStats s;
  s.split = split;
  std::set<std::string> scans;
  for (const PathRecord& r : data.paths()) {
    scans.insert(r.scan);
    if (r.path.size() > 1) ++s.edges_per_path[r.path.size() - 1];
    if (r.distance) s.distances.push_back(*r.distance);
    for (const std::string& instruction : r.instructions) {
      const auto tokens = split_sentence(instruction);
      s.tokens.push_back(static_cast<double>(tokens.size()));
      vocabulary.insert(tokens.begin(), tokens.end());
    }
  }
  s.paths = data.paths().size();
  s.instructions = s.tokens.size();
  s.scans = scans.size();
  std::sort(s.distances.begin(), s.distances.end());
  std::sort(s.tokens.begin(), s.tokens.end());
  return s;
}

void read_bbox(const std::filesystem::path& dir, WorldStats& stats) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  std::set<std::string> names;
  simdjson::dom::parser parser;
  for (const auto& file : files) {
    const std::string source = file.string();
    const std::string text = read_text_file(file);
    auto root = detail::object(detail::parse_json(parser, text, source), source, "top level");
    for (auto [viewpoint, objects] : root) {
      for (auto [id, object] : detail::object(objects, source, std::string(viewpoint))) {
        const std::string item = fmt::format("{}: object {}", std::string(viewpoint), std::string(id));
        auto obj = detail::object(object, source, item);
        names.insert(detail::string(detail::field(obj, "name", source, item), source, item + ".name"));
        ++stats.object_entries;
        if (detail::array(detail::field(obj, "visible_pos", source, item), source, item + ".visible_pos")
                .size() > 0)
          ++stats.visible_entries;
      }
    }
  }
  stats.bbox_files = files.size();
  stats.object_names = names.size();
}

}  // namespace

WorldStats compute_world_stats(const std::filesystem::path& dir) {
  WorldStats stats;
  const ScanSet scans = ScanSet::load(dir / "connectivity");
  std::vector<GraphStats> per_scan;
  for (std::size_t i = 0; i < scans.size(); ++i) {
    per_scan.push_back(compute_stats(scans.scan_at(i), scans.paths_at(i)));
    stats.viewpoints_per_scan.push_back(static_cast<double>(scans.scan_at(i).size()));
  }
  std::sort(stats.viewpoints_per_scan.begin(), stats.viewpoints_per_scan.end());
  stats.scans = scans.size();
  stats.graph = combine_stats(per_scan);
  std::set<std::string> vocabulary;
  for (const std::string split : {"train", "val_seen", "val_unseen", "test"}) {
    const auto file = dir / "R2R" / ("R2R_" + split + ".json");
    if (std::filesystem::exists(file)) stats.splits.push_back(read_split(file, split, vocabulary));
  }
  stats.vocabulary = vocabulary.size();
  if (std::filesystem::is_directory(dir / "BBox")) read_bbox(dir / "BBox", stats);
  return stats;
}

std::string format_world_stats(const std::vector<std::pair<std::string, WorldStats>>& columns) {
  std::vector<std::pair<std::string, std::vector<std::string>>> rows;
  auto row = [&](const std::string& name, auto cell) {
    std::vector<std::string> cells;
    for (const auto& [label, s] : columns) cells.push_back(cell(s));
    rows.push_back({name, cells});
  };
  auto five = [](const std::vector<double>& v) {
    return fmt::format("{:.2f} / {:.2f} / {:.2f} / {:.2f}", v.empty() ? 0.0 : v.front(),
                       linear_quantile(v, 0.5), mean(v), v.empty() ? 0.0 : v.back());
  };
  row("scans", [](const WorldStats& s) { return fmt::format("{}", s.scans); });
  row("viewpoints/scan min/med/mean/max", [&](const WorldStats& s) { return five(s.viewpoints_per_scan); });
  row("graph nodes / edges",
      [](const WorldStats& s) { return fmt::format("{} / {}", s.graph.nodes, s.graph.edges); });
  row("mean degree", [](const WorldStats& s) { return fmt::format("{:.2f}", s.graph.mean_degree()); });
  row("degree histogram", [](const WorldStats& s) {
    std::string out;
    const double nodes = static_cast<double>(std::max<std::size_t>(s.graph.nodes, 1));
    for (auto [degree, count] : s.graph.degree_histogram)
      out += fmt::format("{}{}:{:.0f}%", out.empty() ? "" : " ", degree,
                         100.0 * static_cast<double>(count) / nodes);
    return out;
  });
  row("edge m p5/med/mean/p95/max", [](const WorldStats& s) {
    const auto& e = s.graph.edge_lengths;
    return fmt::format("{:.2f} / {:.2f} / {:.2f} / {:.2f} / {:.2f}", linear_quantile(e, 0.05),
                       linear_quantile(e, 0.5), mean(e), linear_quantile(e, 0.95),
                       e.empty() ? 0.0 : e.back());
  });
  for (const std::string split : {"train", "val_seen", "val_unseen", "test"}) {
    auto find = [split](const WorldStats& s) -> const SplitStats* {
      for (const auto& x : s.splits)
        if (x.split == split) return &x;
      return nullptr;
    };
    row(split + " paths / instr / scans", [&](const WorldStats& s) {
      const SplitStats* x = find(s);
      return x ? fmt::format("{} / {} / {}", x->paths, x->instructions, x->scans) : std::string("-");
    });
    if (split == "test") {
      row(split + " tokens/instr min/med/mean/max", [&](const WorldStats& s) {
        const SplitStats* x = find(s);
        return x ? five(x->tokens) : std::string("-");
      });
      continue;
    }
    row(split + " edges/path", [&](const WorldStats& s) {
      const SplitStats* x = find(s);
      if (!x) return std::string("-");
      std::string out;
      for (auto [edges, count] : x->edges_per_path)
        out += fmt::format("{}{}:{}", out.empty() ? "" : " ", edges, count);
      return out;
    });
    row(split + " distance m min/med/mean/max", [&](const WorldStats& s) {
      const SplitStats* x = find(s);
      return x ? five(x->distances) : std::string("-");
    });
    row(split + " tokens/instr min/med/mean/max", [&](const WorldStats& s) {
      const SplitStats* x = find(s);
      return x ? five(x->tokens) : std::string("-");
    });
  }
  row("vocabulary (tokens)", [](const WorldStats& s) { return fmt::format("{}", s.vocabulary); });
  row("BBox files", [](const WorldStats& s) { return fmt::format("{}", s.bbox_files); });
  row("objects per viewpoint", [](const WorldStats& s) {
    return fmt::format(
        "{:.2f}",
        s.bbox_files ? static_cast<double>(s.object_entries) / static_cast<double>(s.bbox_files) : 0.0);
  });
  row("entries seen in a view", [](const WorldStats& s) {
    return fmt::format("{:.0f}%", s.object_entries ? 100.0 * static_cast<double>(s.visible_entries) /
                                                         static_cast<double>(s.object_entries)
                                                   : 0.0);
  });
  row("object names", [](const WorldStats& s) { return fmt::format("{}", s.object_names); });

  std::size_t name_width = 0;
  for (const auto& [name, cells] : rows) name_width = std::max(name_width, name.size());
  std::vector<std::size_t> widths;
  for (const auto& [label, s] : columns) widths.push_back(label.size());
  for (const auto& [name, cells] : rows)
    for (std::size_t c = 0; c < cells.size(); ++c) widths[c] = std::max(widths[c], cells[c].size());
  std::string out = fmt::format("| {:<{}} |", "", name_width);
  for (std::size_t c = 0; c < columns.size(); ++c)
    out += fmt::format(" {:<{}} |", columns[c].first, widths[c]);
  out += "\n|" + std::string(name_width + 2, '-') + "|";
  for (std::size_t w : widths) out += std::string(w + 2, '-') + "|";
  out += "\n";
  for (const auto& [name, cells] : rows) {
    out += fmt::format("| {:<{}} |", name, name_width);
    for (std::size_t c = 0; c < cells.size(); ++c) out += fmt::format(" {:<{}} |", cells[c], widths[c]);
    out += "\n";
  }
  return out;
}

}  // namespace avln::graph
