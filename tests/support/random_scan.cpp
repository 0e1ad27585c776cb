#include "random_scan.hpp"

#include <fmt/format.h>

namespace avln::test {

std::string connectivity_json(int n, const std::vector<double>& positions, const std::vector<bool>& edges,
                              const std::vector<bool>& excluded) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) {
    if (i) out += ",";
    const double* p = &positions[3 * static_cast<std::size_t>(i)];
    out +=
        fmt::format(R"({{"image_id":"vp{:03d}","pose":[1,0,0,{},0,1,0,{},0,0,1,{},0,0,0,1],"included":{},)",
                    i, p[0], p[1], p[2], excluded[static_cast<std::size_t>(i)] ? "false" : "true");
    out += "\"height\":1.5,\"unobstructed\":[";
    for (int j = 0; j < n; ++j) {
      const int a = std::min(i, j), b = std::max(i, j);
      const bool on = i != j && edges[static_cast<std::size_t>(a * n + b)];
      out += j ? (on ? ",true" : ",false") : (on ? "true" : "false");
    }
    out += "]}";
  }
  return out + "]";
}

rc::Gen<graph::Scan> gen_scan(int max_viewpoints) {
  return rc::gen::exec([max_viewpoints] {
    const int n = *rc::gen::inRange(1, max_viewpoints + 1);
    const auto coordinate = rc::gen::map(rc::gen::inRange(-2000, 2001), [](int v) { return v / 100.0; });
    const auto positions =
        *rc::gen::container<std::vector<double>>(static_cast<std::size_t>(3 * n), coordinate);
    const int density = *rc::gen::inRange(5, 80);
    const auto edge = rc::gen::map(rc::gen::inRange(0, 100), [density](int v) { return v < density; });
    const auto edges = *rc::gen::container<std::vector<bool>>(static_cast<std::size_t>(n * n), edge);
    const auto exclude = rc::gen::map(rc::gen::inRange(0, 100), [](int v) { return v < 10; });
    const auto excluded = *rc::gen::container<std::vector<bool>>(static_cast<std::size_t>(n), exclude);
    return graph::Scan::parse(connectivity_json(n, positions, edges, excluded), "random", "random.json");
  });
}

}  // namespace avln::test
