#include <fmt/format.h>

#include <algorithm>
#include <avln/evaluation/error.hpp>
#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/path_metrics.hpp>
#include <cmath>
#include <unordered_set>

namespace avln::evaluation {
namespace {

constexpr std::size_t kMpInstructionsPerPath = 3;
constexpr double kEnvDropSplFloor = 0.01;
constexpr std::size_t kListedIds = 10;

std::string id_item(const std::string& instr_id) { return "instr_id " + instr_id; }

// "a, b, c" for the first kListedIds ids, then "... (N in all)".
std::string list_ids(const std::vector<std::string>& ids) {
  std::string out;
  for (std::size_t i = 0; i < std::min(ids.size(), kListedIds); ++i) out += (i ? ", " : "") + ids[i];
  if (ids.size() > kListedIds) out += fmt::format(", ... ({} in all)", ids.size());
  return out;
}

// The vertex of `viewpoint`, which must be a graph node; `where` names the entry in errors and is
// called only to throw one.
template <class Where>
graph::VertexId resolve(const graph::Scan& scan, const std::string& viewpoint, const std::string& source,
                        const std::string& instr_id, Where where) {
  const auto v = scan.find(viewpoint);
  if (!v)
    throw Error(source, id_item(instr_id),
                fmt::format("{}: unknown viewpoint {} in scan {}", where(), viewpoint, scan.name()));
  if (!scan.is_node(*v)) {
    throw Error(source, id_item(instr_id),
                fmt::format("{}: viewpoint {} is not a navigation graph node", where(), viewpoint));
  }
  return *v;
}

}  // namespace

Variant parse_variant(std::string_view name) {
  if (const auto variant = parse_enum<Variant>(name)) return *variant;
  throw Error("", fmt::format("variant '{}'", name),
              "unknown variant (expected one of: " + enum_choices<Variant>() + ")");
}

Variant resolve_variant(std::string_view name, const graph::Dataset& dataset, const std::string& file) {
  const auto& paths = dataset.paths();
  const auto odd =
      std::find_if(paths.begin(), paths.end(), [](const auto& p) { return p.instructions.size() != 3; });
  if (name == "auto") return odd == paths.end() ? Variant::mp : Variant::envdrop;
  const Variant variant = parse_variant(name);
  if (variant == Variant::mp && odd != paths.end())
    throw Error(
        file, "path_id " + std::to_string(odd->path_id),
        std::to_string(odd->instructions.size()) +
            " instruction(s), but MP's rules score ids _0.._2 of every path (use auto or envdrop rules)");
  return variant;
}

Summary summarize(const std::vector<EpisodeMetrics>& episodes) {
  Summary s;
  s.num_scored = episodes.size();
  if (episodes.empty()) return s;
  for (const auto& e : episodes) {
    s.success_rate += e.success ? 1.0 : 0.0;
    s.oracle_success_rate += e.oracle_success ? 1.0 : 0.0;
    s.nav_error += e.ne;
    s.oracle_error += e.oe;
    s.length += e.tl;
    s.steps += static_cast<double>(e.steps);
    s.spl += e.spl;
    s.ndtw += e.ndtw;
    s.sdtw += e.sdtw;
    s.cls += e.cls;
    s.shortest_path_length_mean += e.sp;
  }
  const double n = static_cast<double>(episodes.size());
  for (double* field : {&s.success_rate, &s.oracle_success_rate, &s.nav_error, &s.oracle_error, &s.length,
                        &s.steps, &s.spl, &s.ndtw, &s.sdtw, &s.cls, &s.shortest_path_length_mean}) {
    *field /= n;
  }
  return s;
}

Evaluator::Evaluator(const graph::ScanSet& scans, std::vector<graph::Episode> episodes, Options options)
    : options_(options) {
  if (episodes.empty()) throw Error("", "episodes", "no episodes to evaluate");
  // MP: one target per path_id (ids _0.._2); ED: one per episode (its own instr_id).
  std::unordered_map<long long, std::size_t> target_of_path;
  for (const auto& ep : episodes) {
    const std::string item = id_item(ep.instr_id);
    if (!ep.has_goal()) throw Error("", item, "episode has no goal (test split?), it cannot be scored");
    if (!scans.contains(ep.scan)) throw Error("", item, fmt::format("unknown scan {}", ep.scan));
    if (options_.variant == Variant::mp) {
      if (const auto it = target_of_path.find(ep.path_id); it != target_of_path.end()) {
        const Target& seen = targets_[it->second];
        if (seen.scan->name() != ep.scan || seen.reference.size() != ep.path.size() ||
            !std::equal(
                ep.path.begin(), ep.path.end(), seen.reference.begin(),
                [&](const std::string& vp, graph::VertexId v) { return seen.scan->viewpoint_id(v) == vp; })) {
          throw Error("", item, fmt::format("path_id {} appears with two different paths", ep.path_id));
        }
        continue;
      }
    }
    Target target;
    target.scan = &scans.scan(ep.scan);
    target.paths = &scans.paths(ep.scan);
    for (std::size_t k = 0; k < ep.path.size(); ++k) {
      target.reference.push_back(
          resolve(*target.scan, ep.path[k], "", ep.instr_id, [k] { return fmt::format("path[{}]", k); }));
    }
    target.shortest = target.paths->distance(target.reference.front(), target.reference.back());
    if (!std::isfinite(target.shortest)) throw Error("", item, "goal unreachable from the start");
    targets_.push_back(std::move(target));
    const std::size_t index = targets_.size() - 1;
    std::vector<std::string> ids;
    if (options_.variant == Variant::mp) {
      target_of_path.emplace(ep.path_id, index);
      for (std::size_t j = 0; j < kMpInstructionsPerPath; ++j)
        ids.push_back(fmt::format("{}_{}", ep.path_id, j));
    } else {
      ids.push_back(ep.instr_id);
    }
    for (auto& id : ids) {
      if (!slot_of_.emplace(id, Slot{index, expected_.size()}).second)
        throw Error("", id_item(id), "two episodes share this instr_id");
      expected_.push_back(std::move(id));
    }
  }
}

EpisodeMetrics Evaluator::score(const std::string& instr_id, const graph::Trajectory& trajectory,
                                const std::string& source) const {
  const auto it = slot_of_.find(instr_id);
  if (it == slot_of_.end()) throw Error(source, id_item(instr_id), "not an expected instr_id");
  return score_target(targets_[it->second.target], instr_id, trajectory, source);
}

EpisodeMetrics Evaluator::score_target(const Target& target, const std::string& instr_id,
                                       const graph::Trajectory& trajectory, const std::string& source) const {
  if (trajectory.empty()) throw Error(source, id_item(instr_id), "empty trajectory");
  const graph::Scan& scan = *target.scan;
  const graph::ShortestPaths& paths = *target.paths;
  std::vector<graph::VertexId> visited;
  visited.reserve(trajectory.size());
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    if (k > 0 && trajectory[k].viewpoint == trajectory[k - 1].viewpoint) {  // a turn: no new look-up
      visited.push_back(visited.back());
      continue;
    }
    visited.push_back(resolve(scan, trajectory[k].viewpoint, source, instr_id,
                              [k] { return fmt::format("trajectory[{}]", k); }));
  }
  const graph::VertexId start = target.reference.front();
  const graph::VertexId goal = target.reference.back();
  if (visited.front() != start) {
    throw Error(source, id_item(instr_id),
                fmt::format("trajectory starts at {}, not at the episode start {}",
                            trajectory.front().viewpoint, scan.viewpoint_id(start)));
  }
  EpisodeMetrics m;
  m.instr_id = instr_id;
  for (std::size_t k = 1; k < visited.size(); ++k) {
    const graph::VertexId prev = visited[k - 1];
    const graph::VertexId curr = visited[k];
    if (prev == curr) continue;
    if (!scan.adjacent(prev, curr)) {
      if (!options_.allow_jumps) {
        throw Error(
            source, id_item(instr_id),
            fmt::format("trajectory[{}] -> [{}]: move {} -> {} does not follow a navigation graph edge",
                        k - 1, k, trajectory[k - 1].viewpoint, trajectory[k].viewpoint));
      }
      if (!std::isfinite(paths.distance(prev, curr))) {
        throw Error(source, id_item(instr_id),
                    fmt::format("trajectory[{}] -> [{}]: {} is unreachable from {}", k - 1, k,
                                trajectory[k].viewpoint, trajectory[k - 1].viewpoint));
      }
    }
  }
  m.tl = graph::geodesic_length(paths, visited);
  m.ne = paths.distance(visited.back(), goal);
  m.oe = paths.distance(visited.front(), goal);
  for (graph::VertexId v : visited) m.oe = std::min(m.oe, paths.distance(v, goal));
  m.sp = target.shortest;
  m.steps = trajectory.size() - 1;
  const std::vector<graph::VertexId> query =
      options_.dedupe ? graph::without_consecutive_repeats(visited) : visited;
  m.ndtw = ndtw(paths, target.reference, query, options_.dtw_threshold);
  m.sdtw = success_weighted_ndtw(m.ndtw, m.ne, options_.success_distance);
  m.cls = cls(paths, target.reference, query, options_.dtw_threshold);
  m.success = m.ne < options_.success_distance;
  m.oracle_success = m.oe < options_.success_distance;
  const double floor = options_.variant == Variant::envdrop ? kEnvDropSplFloor : 0.0;
  const double denominator = std::max({m.tl, m.sp, floor});
  m.spl = m.success ? (denominator > 0 ? m.sp / denominator : 1.0) : 0.0;
  return m;
}

Evaluation Evaluator::evaluate(const std::vector<graph::EpisodeResult>& results,
                               const std::string& source) const {
  Evaluation out;
  std::vector<char> scored(expected_.size(), 0);
  std::vector<std::string> unexpected;
  std::vector<std::string> repeated;
  out.episodes.reserve(std::min(results.size(), expected_.size()));
  for (const auto& result : results) {
    const auto it = slot_of_.find(result.instr_id);
    if (it == slot_of_.end()) {
      unexpected.push_back(result.instr_id);
      continue;
    }
    if (scored[it->second.position]) {
      repeated.push_back(result.instr_id);
      continue;
    }
    scored[it->second.position] = 1;
    out.episodes.push_back(
        score_target(targets_[it->second.target], result.instr_id, result.trajectory, source));
  }
  std::vector<std::string> missing;
  for (std::size_t i = 0; i < expected_.size(); ++i) {
    if (!scored[i]) missing.push_back(expected_[i]);
  }
  if (!missing.empty()) {
    throw Error(source, id_item(missing.front()),
                fmt::format("missing {} of {} expected instr_ids ({} rules): {}", missing.size(),
                            expected_.size(), enum_name(options_.variant), list_ids(missing)));
  }
  if (!unexpected.empty()) {
    out.warnings.push_back(fmt::format("{}: ignored {} unexpected instr_id(s): {}", source, unexpected.size(),
                                       list_ids(unexpected)));
  }
  if (!repeated.empty()) {
    out.warnings.push_back(
        fmt::format("{}: ignored {} repeated instr_id(s) (the first occurrence counts): {}", source,
                    repeated.size(), list_ids(repeated)));
  }
  out.summary = summarize(out.episodes);
  return out;
}

}  // namespace avln::evaluation
