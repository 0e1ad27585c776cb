// The official R2R evaluation (MP `tasks/R2R/eval.py`) and its EnvDrop variant, plus nDTW, SDTW, CLS.
// Usage: avln::evaluation::Evaluator ev(scans, dataset.episodes(), {.variant = Variant::mp});
//        Evaluation out = ev.evaluate(avln::evaluation::read_results("results.json"), "results.json");
//
// Which ids are scored (docs/conventions.md section 4.2):
// * Variant::mp: "<path_id>_0", "_1", "_2" for every path, whatever its instruction count; the ground
//   truth is the path's record. A missing id is an error; only the first occurrence of an id counts;
//   other ids are ignored with a warning (Evaluation::warnings; the library prints nothing).
// * Variant::envdrop: the episodes' own instr_ids (every instruction); SPL divides by max(TL, sp, 0.01).
// Per episode (section 4.3), d = source-rooted graph distance: ne = d(final, goal); oe = d(v*, goal) for
// the first entry v* with the smallest d(v, goal); tl = sum of d(prev, curr) over consecutive entries;
// sp = d(start, goal); steps = entries - 1. nDTW, SDTW and CLS (section 4.5) use the reference path
// and the trajectory's viewpoints, with consecutive repeats removed unless Options::dedupe is false.
// Every trajectory is validated: not empty, known graph viewpoints, first entry = the episode start,
// every move along a graph edge (unless Options::allow_jumps: a jump is then charged its geodesic
// length, as ED and SF do). Violations throw evaluation::Error naming the results file and instr_id.
//
// Lifetimes and threads: an Evaluator refers to its ScanSet, which must outlive it (a temporary is
// refused), and holds its own copy of the episodes. It changes nothing after construction: evaluate()
// and score() may run on several threads at once.
#pragma once

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/data/trajectory.hpp>
#include <avln/graph/enum_names.hpp>
#include <avln/graph/scan_set.hpp>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace avln::evaluation {

enum class Variant { mp, envdrop };

}  // namespace avln::evaluation

template <>
struct avln::EnumNames<avln::evaluation::Variant> {
  using Variant = avln::evaluation::Variant;
  static constexpr std::array<std::pair<Variant, std::string_view>, 2> table{
      {{Variant::mp, "mp"}, {Variant::envdrop, "envdrop"}}};
};

namespace avln::evaluation {

// "mp" or "envdrop" (avln::enum_name gives the name back); throws evaluation::Error naming the bad
// value and the choices otherwise.
Variant parse_variant(std::string_view name);
// The id rules to score `dataset` (read from `file`) with: `name` "auto" picks mp when every path has
// three instructions and envdrop otherwise; "mp" on a file with another instruction count throws
// evaluation::Error(file, "path_id <id>", ...), since MP's rules would miss ids; "envdrop" always fits.
Variant resolve_variant(std::string_view name, const graph::Dataset& dataset, const std::string& file);

struct Options {
  Variant variant = Variant::mp;
  bool dedupe = true;             // nDTW/SDTW/CLS on de-duplicated viewpoints (the reference metrics)
  bool allow_jumps = false;       // charge a non-adjacent move its geodesic length instead of failing
  double success_distance = 3.0;  // SR/OSR: ne < this; SDTW: ne <= this
  double dtw_threshold = 3.0;     // d_th of nDTW and CLS
};

struct EpisodeMetrics {
  std::string instr_id;
  double ne = 0;  // navigation error
  double oe = 0;  // oracle error
  double tl = 0;  // trajectory length
  double sp = 0;  // shortest start -> goal distance
  std::size_t steps = 0;
  double ndtw = 0;
  double sdtw = 0;
  double cls = 0;
  bool success = false;
  bool oracle_success = false;
  double spl = 0;
};

// Means over the scored episodes (np.average: every episode weighs the same).
struct Summary {
  std::size_t num_scored = 0;
  double success_rate = 0;
  double oracle_success_rate = 0;
  double nav_error = 0;
  double oracle_error = 0;
  double length = 0;
  double steps = 0;
  double spl = 0;
  double ndtw = 0;
  double sdtw = 0;
  double cls = 0;
  double shortest_path_length_mean = 0;
};

struct Evaluation {
  std::vector<EpisodeMetrics> episodes;  // scored episodes in results-file order
  Summary summary;
  std::vector<std::string> warnings;  // ignored unexpected or repeated instr_ids
};

Summary summarize(const std::vector<EpisodeMetrics>& episodes);

class Evaluator {
 public:
  // Resolves every episode against `scans` (which must outlive the evaluator). Throws
  // evaluation::Error naming the instr_id for an unknown scan or viewpoint, an episode without a goal
  // (test split), or ids that two different episodes share.
  Evaluator(const graph::ScanSet& scans, std::vector<graph::Episode> episodes, Options options = {});
  Evaluator(const graph::ScanSet&& scans, std::vector<graph::Episode> episodes,
            Options options = {}) = delete;

  // Scores `results` by the variant's id rules; `source` names the results in errors.
  Evaluation evaluate(const std::vector<graph::EpisodeResult>& results,
                      const std::string& source = "results") const;
  // Scores one trajectory of an expected id (throws for an unexpected one).
  EpisodeMetrics score(const std::string& instr_id, const graph::Trajectory& trajectory,
                       const std::string& source = "results") const;

  // The ids evaluate() requires, in episode order.
  const std::vector<std::string>& expected_ids() const noexcept { return expected_; }
  const Options& options() const noexcept { return options_; }

 private:
  struct Target {
    const graph::Scan* scan;
    const graph::ShortestPaths* paths;
    std::vector<graph::VertexId> reference;
    double shortest = 0;
  };

  EpisodeMetrics score_target(const Target& target, const std::string& instr_id,
                              const graph::Trajectory& trajectory, const std::string& source) const;

  Options options_;
  std::vector<Target> targets_;
  std::vector<std::string> expected_;
  struct Slot {
    std::size_t target;    // index in targets_
    std::size_t position;  // index in expected_
  };
  std::unordered_map<std::string, Slot> slot_of_;  // expected instr_id -> its target and position
};

}  // namespace avln::evaluation
