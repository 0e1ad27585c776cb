#include <avln/detail/json.hpp>
#include <avln/graph/data/r2r_json.hpp>

namespace avln::graph {

std::string r2r_json(std::span<const PathRecord> records) {
  detail::JsonWriter w;
  w.raw("[");
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& r = records[i];
    w.raw(i ? ",\n{" : "\n{");
    if (r.distance) w.key("distance").num(*r.distance).raw(", ");
    w.key("scan").str(r.scan).raw(", ").key("path_id").num(r.path_id).raw(", ").key("path").raw("[");
    for (std::size_t j = 0; j < r.path.size(); ++j) (j ? w.raw(", ") : w).str(r.path[j]);
    w.raw("], ").key("heading").num(r.heading).raw(", ").key("instructions").raw("[");
    for (std::size_t j = 0; j < r.instructions.size(); ++j) (j ? w.raw(", ") : w).str(r.instructions[j]);
    w.raw("]}");
  }
  w.raw("\n]\n");
  return w.take();
}

}  // namespace avln::graph
