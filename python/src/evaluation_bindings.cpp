// Bindings of the evaluator: summaries with the official metric names, per-episode columns with the
// names of MP's eval.py, results files.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <avln/evaluation/evaluator.hpp>
#include <avln/evaluation/report.hpp>
#include <avln/evaluation/results.hpp>
#include <string>
#include <vector>

#include "bindings.hpp"

namespace avln::python {

namespace {

// The metrics file's names and order (evaluation::summary_means).
py::dict summary_dict(const evaluation::Summary& s) {
  py::dict d;
  d["num_scored"] = s.num_scored;
  for (const auto& [name, value] : evaluation::summary_means(s)) d[py::str(std::string(name))] = value;
  return d;
}

// Per-episode values as columns, keyed as MP's eval.py keys self.scores (plus avln's extra columns).
py::dict episode_columns(const std::vector<evaluation::EpisodeMetrics>& episodes) {
  py::list ids, ne, oe, tl, steps, sp, ndtw, sdtw, cls, success, oracle, spl;
  for (const auto& e : episodes) {
    ids.append(e.instr_id);
    ne.append(e.ne);
    oe.append(e.oe);
    tl.append(e.tl);
    steps.append(e.steps);
    sp.append(e.sp);
    ndtw.append(e.ndtw);
    sdtw.append(e.sdtw);
    cls.append(e.cls);
    success.append(e.success);
    oracle.append(e.oracle_success);
    spl.append(e.spl);
  }
  py::dict d;
  d["instr_id"] = ids;
  d["nav_errors"] = ne;
  d["oracle_errors"] = oe;
  d["trajectory_lengths"] = tl;
  d["trajectory_steps"] = steps;
  d["shortest_path_lengths"] = sp;
  d["ndtw"] = ndtw;
  d["sdtw"] = sdtw;
  d["cls"] = cls;
  d["success"] = success;
  d["oracle_success"] = oracle;
  d["spl"] = spl;
  return d;
}

py::dict evaluation_dict(const evaluation::Evaluation& e) {
  py::dict d;
  d["summary"] = summary_dict(e.summary);
  d["scores"] = episode_columns(e.episodes);
  d["warnings"] = e.warnings;
  return d;
}

std::vector<graph::Episode> concatenated(const std::vector<const graph::Dataset*>& datasets) {
  std::vector<graph::Episode> episodes;
  for (const auto* d : datasets) episodes.insert(episodes.end(), d->episodes().begin(), d->episodes().end());
  return episodes;
}

}  // namespace

void bind_evaluation(py::module_& m) {
  py::class_<evaluation::Evaluator>(m, "Evaluator", "The official R2R evaluator (docs/conventions.md 4).")
      .def(py::init([](const graph::ScanSet& scans, const std::vector<const graph::Dataset*>& datasets,
                       const std::string& variant, bool dedupe, bool allow_jumps, double success_distance) {
             evaluation::Options options;
             options.variant = evaluation::parse_variant(variant);
             options.dedupe = dedupe;
             options.allow_jumps = allow_jumps;
             options.success_distance = success_distance;
             return std::make_unique<evaluation::Evaluator>(scans, concatenated(datasets), options);
           }),
           py::arg("scans"), py::arg("datasets"), py::arg("variant") = "mp", py::arg("dedupe") = true,
           py::arg("allow_jumps") = false, py::arg("success_distance") = 3.0, py::keep_alive<1, 2>())
      .def_property_readonly("expected_ids", &evaluation::Evaluator::expected_ids)
      .def(
          "evaluate_file",
          [](const evaluation::Evaluator& ev, const std::filesystem::path& file) {
            return evaluation_dict(ev.evaluate(evaluation::read_results(file), file.string()));
          },
          py::arg("file"), "Scores a results file (list or dict format, .gz too).")
      .def(
          "evaluate_json",
          [](const evaluation::Evaluator& ev, const std::string& json, const std::string& source) {
            return evaluation_dict(ev.evaluate(evaluation::parse_results(json, source), source));
          },
          py::arg("json"), py::arg("source") = "results", "Scores a results document given as JSON text.");
}

}  // namespace avln::python
