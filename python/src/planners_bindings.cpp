// Bindings of the planners layer: the navigator driving a scorer written in Python, the observation
// features it passes (numpy views of the navigator's own matrices), the route sampler, the teacher.
#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <avln/planners/baseline_agents.hpp>
#include <avln/planners/error.hpp>
#include <avln/planners/navigator.hpp>
#include <avln/planners/observation_features.hpp>
#include <avln/planners/route_sampler.hpp>
#include <avln/planners/teacher.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"

namespace avln::python {

namespace {

using planners::StepObservation;

// A read-only float32 view of a row-major matrix, alive through `base` (the observation's handle).
py::array matrix_view(const planners::FeatureMatrix& m, py::handle base) {
  const auto cols = static_cast<py::ssize_t>(m.cols());
  py::array_t<float> view(
      {static_cast<py::ssize_t>(m.rows()), cols},
      {cols * static_cast<py::ssize_t>(sizeof(float)), static_cast<py::ssize_t>(sizeof(float))}, m.data(),
      base);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

// The planners::Scorer over a Python object with begin(episodes), score(observations) -> one logit
// vector (K + 1, STOP last) per observation, and optionally reorder(parents), end() and
// needs_features (a bool or a method).
class PythonScorer final : public planners::Scorer {
 public:
  explicit PythonScorer(py::object scorer) : scorer_(std::move(scorer)) {
    if (py::hasattr(scorer_, "needs_features")) {
      py::object needs = scorer_.attr("needs_features");
      needs_features_ = PyCallable_Check(needs.ptr()) ? needs().cast<bool>() : needs.cast<bool>();
    }
  }

  bool needs_features() const override { return needs_features_; }

  void begin(std::span<const graph::Episode> episodes) override {
    py::list list(episodes.size());
    for (std::size_t i = 0; i < episodes.size(); ++i) list[i] = py::cast(episodes[i]);
    scorer_.attr("begin")(list);
  }

  void score(std::span<const StepObservation> observations, std::vector<planners::Logits>& logits) override {
    py::list views(observations.size());
    for (std::size_t i = 0; i < observations.size(); ++i)
      views[i] = py::cast(&observations[i], py::return_value_policy::reference);
    const py::object out = scorer_.attr("score")(views);
    const auto rows = out.cast<py::sequence>();
    if (rows.size() != observations.size())
      throw planners::Error(
          "scorer", "score()",
          fmt::format("returned {} logit vectors for {} observations", rows.size(), observations.size()));
    logits.resize(observations.size());
    for (std::size_t i = 0; i < observations.size(); ++i) logits[i] = rows[i].cast<planners::Logits>();
  }

  void reorder(std::span<const std::size_t> parents) override {
    if (!py::hasattr(scorer_, "reorder"))
      throw planners::Error("scorer", "reorder()", "the Python scorer has no reorder method");
    scorer_.attr("reorder")(std::vector<std::size_t>(parents.begin(), parents.end()));
  }

  void end() override {
    if (py::hasattr(scorer_, "end")) scorer_.attr("end")();
  }

 private:
  py::object scorer_;
  bool needs_features_ = false;
};

py::list results_list(const std::vector<graph::EpisodeResult>& results) {
  py::list out(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    py::list trajectory(results[i].trajectory.size());
    for (std::size_t k = 0; k < results[i].trajectory.size(); ++k) {
      const auto& e = results[i].trajectory[k];
      trajectory[k] = py::make_tuple(e.viewpoint, e.heading, e.elevation);
    }
    py::dict item;
    item["instr_id"] = results[i].instr_id;
    item["trajectory"] = trajectory;
    out[i] = item;
  }
  return out;
}

struct PyNavigator {
  std::unique_ptr<PythonScorer> scorer;
  std::unique_ptr<planners::Navigator> navigator;
};

std::vector<std::filesystem::path> as_paths(const std::vector<std::string>& files) {
  return {files.begin(), files.end()};
}

}  // namespace

void bind_planners(py::module_& m) {
  py::class_<StepObservation>(
      m, "StepObservation",
      "What one episode observes at one navigator step. Valid only during the score() call "
      "that receives it; panorama and candidate_features are views without copies.")
      .def_readonly("slot", &StepObservation::slot)
      .def_property_readonly("instr_id", [](const StepObservation& o) { return o.episode->instr_id; })
      .def_property_readonly(
          "episode", [](const StepObservation& o) { return o.episode; }, py::return_value_policy::reference)
      .def_property_readonly("scan", [](const StepObservation& o) { return o.scan->name(); })
      .def_property_readonly("viewpoint",
                             [](const StepObservation& o) { return o.scan->viewpoint_id(o.viewpoint); })
      .def_readonly("ix", &StepObservation::viewpoint)
      .def_readonly("heading", &StepObservation::heading)
      .def_readonly("elevation", &StepObservation::elevation)
      .def_readonly("view_index", &StepObservation::view_index)
      .def_property_readonly("candidates", [](const StepObservation& o) { return *o.candidates; })
      .def_property_readonly("candidate_ids",
                             [](const StepObservation& o) {
                               py::list ids;
                               for (const auto& c : *o.candidates)
                                 ids.append(o.scan->viewpoint_id(c.viewpoint));
                               return ids;
                             })
      .def_readonly("teacher_action", &StepObservation::teacher_action)
      .def_readonly("distance_to_goal", &StepObservation::distance_to_goal)
      .def_property_readonly("stop_action", &StepObservation::stop_action)
      .def_property_readonly(
          "panorama",
          [](py::object self) { return matrix_view(self.cast<const StepObservation&>().panorama, self); })
      .def_property_readonly("candidate_features", [](py::object self) {
        return matrix_view(self.cast<const StepObservation&>().candidate_features, self);
      });

  py::class_<planners::ObservationSource>(m, "ObservationSource")
      .def_property_readonly("feature_size", &planners::ObservationSource::feature_size);
  py::class_<planners::ObservationFeatures, planners::ObservationSource>(
      m, "ObservationFeatures", "Navigator features over any Observations: [view features ; angle feature].")
      .def(py::init([](const graph::Observations& observations, int angle_size) {
             return std::make_unique<planners::ObservationFeatures>(observations, angle_size);
           }),
           py::arg("observations"), py::arg("angle_size") = graph::kAngleFeatureSize, py::keep_alive<1, 2>());

  py::class_<PyNavigator>(m, "Navigator",
                          "The lock-step navigator (planners/navigator.hpp) over a Python scorer.")
      .def(py::init([](const graph::ScanSet& scans, py::object scorer, const std::string& choice,
                       int max_steps, std::uint64_t seed, const planners::ObservationSource* observations) {
             planners::Navigator::Options options;
             const auto parsed = avln::parse_enum<planners::Choice>(choice);
             if (!parsed)
               throw planners::Error(
                   "navigator", "choice " + choice,
                   "unknown choice (expected " + avln::enum_choices<planners::Choice>() + ")");
             options.choice = *parsed;
             options.max_steps = max_steps;
             options.seed = seed;
             PyNavigator out;
             out.scorer = std::make_unique<PythonScorer>(std::move(scorer));
             out.navigator = std::make_unique<planners::Navigator>(scans, *out.scorer, options, observations);
             return out;
           }),
           py::arg("scans"), py::arg("scorer"), py::arg("choice") = "argmax", py::arg("max_steps") = 35,
           py::arg("seed") = 0, py::arg("observations") = nullptr, py::keep_alive<1, 2>(),
           py::keep_alive<1, 7>())
      .def(
          "run",
          [](PyNavigator& n, const std::vector<graph::Episode>& episodes, std::size_t batch_size) {
            if (batch_size == 0) return results_list(n.navigator->run(episodes));
            return results_list(n.navigator->run_all(episodes, batch_size));
          },
          py::arg("episodes"), py::arg("batch_size") = 0,
          "Runs the episodes (one batch, or batches of batch_size); official-format results.");

  m.def(
      "sample_routes",
      [](const graph::ScanSet& scans, const std::vector<std::string>& scan_names,
         std::optional<std::size_t> count, const std::vector<std::string>& exclude, std::uint64_t seed,
         std::size_t min_edges, std::size_t max_edges, double min_length,
         const std::vector<std::string>& match, long long first_path_id) {
        planners::RouteExclusions exclusions;
        for (const auto& file : exclude) exclusions.add_file(file);
        planners::RouteSamplerOptions options;
        options.seed = seed;
        options.bounds.min_edges = min_edges;
        options.bounds.max_edges = max_edges;
        options.bounds.min_length = min_length;
        if (!match.empty()) options.match = planners::RouteDistribution::load(as_paths(match));
        const auto sample = planners::sample_routes(scans, scan_names, count.value_or(planners::kAllRoutes),
                                                    exclusions, options);
        return py::make_tuple(planners::routes_json(scans, sample.routes, first_path_id), sample.available);
      },
      py::arg("scans"), py::arg("scan_names"), py::arg("count") = py::none(),
      py::arg("exclude") = std::vector<std::string>{}, py::arg("seed") = 0, py::arg("min_edges") = 4,
      py::arg("max_edges") = 6, py::arg("min_length") = 5.0, py::arg("match") = std::vector<std::string>{},
      py::arg("first_path_id") = 0,
      "R2R-protocol routes: (R2R-format JSON text, candidate routes available).");

  m.def(
      "run_baseline",
      [](const std::string& kind, const graph::ScanSet& scans, const std::vector<graph::Episode>& episodes,
         std::uint64_t seed) {
        const auto parsed = avln::parse_enum<planners::BaselineKind>(kind);
        if (!parsed)
          throw planners::Error(
              "baseline", "agent " + kind,
              "unknown agent (expected " + avln::enum_choices<planners::BaselineKind>() + ")");
        return results_list(planners::run_baseline(*parsed, scans, episodes, seed));
      },
      py::arg("kind"), py::arg("scans"), py::arg("episodes"), py::arg("seed") = 0,
      "MP's stop, shortest or random agent on the motion model (docs/conventions.md 5); official results.");
  m.def(
      "mp_teacher_action",
      [](const graph::ScanSet& scans, const graph::DiscreteMotion& sim, const graph::SimState& state,
         py::handle goal) {
        const graph::Scan& scan = sim.scan();
        const planners::Teacher teacher(scan, scans.paths(scan.name()));
        const auto a = teacher.mp_action(sim, state, vertex_of(scan, goal));
        return py::make_tuple(a.index, a.heading, a.elevation);
      },
      py::arg("scans"), py::arg("motion"), py::arg("state"), py::arg("goal"),
      "MP's shortest-path teacher action (index, heading, elevation); (0, 0, 0) at the goal.");
}

}  // namespace avln::python
