#include "toy_world.hpp"

#include <fmt/format.h>

#include <vector>

namespace avln::test {

const graph::ScanSet& toy_scans() {
  static const graph::ScanSet scans = [] {
    const std::vector<std::pair<const char*, std::array<double, 3>>> points{
        {"a", {0, 0, 0}}, {"b", {1, 0, 0}}, {"c", {2, 0, 0}}, {"d", {3, 0, 0}}, {"e", {1, 4, 0}}};
    const bool edges[5][5] = {
        {0, 1, 0, 0, 0}, {1, 0, 1, 0, 1}, {0, 1, 0, 1, 0}, {0, 0, 1, 0, 0}, {0, 1, 0, 0, 0}};
    std::string json = "[";
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& [id, p] = points[i];
      std::string row;
      for (std::size_t j = 0; j < points.size(); ++j)
        row += fmt::format("{}{}", j ? "," : "", edges[i][j] ? "true" : "false");
      json +=
          fmt::format(R"({}{{"image_id": "{}", "pose": [1,0,0,{},0,1,0,{},0,0,1,{},0,0,0,1], "included": true,
                             "unobstructed": [{}], "visible": [{}], "height": 1.5}})",
                      i ? "," : "", id, p[0], p[1], p[2], row, row);
    }
    json += "]";
    std::vector<graph::Scan> list;
    list.push_back(graph::Scan::parse(json, "toy", "toy_connectivity.json"));
    return graph::ScanSet::from_scans(std::move(list), 1);
  }();
  return scans;
}

graph::Dataset toy_dataset(int instructions) {
  std::string list;
  for (int i = 0; i < instructions; ++i) list += fmt::format("{}\"instruction {}\"", i ? ", " : "", i);
  return graph::Dataset::parse(
      fmt::format(
          R"([{{"scan": "toy", "path_id": 1, "path": ["a", "b", "c"], "heading": 0, "instructions": [{}]}}])",
          list),
      "toy.json");
}

}  // namespace avln::test
