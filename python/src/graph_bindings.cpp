// Bindings of the graph layer: scans, shortest paths, datasets, panorama candidates, the angle feature,
// feature caches and object observations, and the synthetic world.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <avln/graph/data/dataset.hpp>
#include <avln/graph/discrete_motion.hpp>
#include <avln/graph/error.hpp>
#include <avln/graph/features/feature_cache.hpp>
#include <avln/graph/features/object_observations.hpp>
#include <avln/graph/panorama.hpp>
#include <avln/graph/scan_set.hpp>
#include <avln/synthetic/synthetic_world.hpp>
#include <memory>
#include <string>
#include <vector>

#include "bindings.hpp"

// ScanSet holds unique_ptrs in a vector, which std::is_copy_constructible does not see through.
template <>
struct pybind11::detail::is_copy_constructible<avln::graph::ScanSet> : std::false_type {};

namespace avln::python {

using graph::VertexId;

graph::VertexId vertex_of(const graph::Scan& scan, const py::handle& viewpoint) {
  if (py::isinstance<py::str>(viewpoint)) return scan.index(viewpoint.cast<std::string>());
  const long long ix = viewpoint.cast<long long>();
  if (ix < 0 || static_cast<std::size_t>(ix) >= scan.size())
    throw graph::Error(scan.name(), fmt::format("viewpoint ix {}", ix),
                       fmt::format("index out of range (the scan has {} viewpoints)", scan.size()));
  return static_cast<VertexId>(ix);
}

namespace {

// The shortest paths of one scan of a ScanSet, with the scan to name viewpoints by their ids.
struct Paths {
  const graph::Scan* scan;
  const graph::ShortestPaths* paths;
};

// A read-only numpy view of `count` values at `data`, kept alive through `base`.
template <class T>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape, py::handle base) {
  std::vector<py::ssize_t> strides(shape.size(), static_cast<py::ssize_t>(sizeof(T)));
  for (std::size_t i = shape.size(); i-- > 1;) strides[i - 1] = strides[i] * shape[i];
  py::array_t<T> view(shape, strides, data, base);
  py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return view;
}

// A numpy array that owns a moved-in vector (no copy of the values).
template <class T>
py::array owning_array(std::vector<T> values, std::vector<py::ssize_t> shape) {
  auto* owner = new std::vector<T>(std::move(values));
  py::capsule free_owner(owner, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>(shape, owner->data(), free_owner);
}

py::list viewpoint_ids(const graph::Scan& scan, std::span<const VertexId> vertices) {
  py::list out(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) out[i] = py::str(scan.viewpoint_id(vertices[i]));
  return out;
}

py::array feature_matrix(const graph::FeatureMatrix& m) {
  std::vector<float> values(m.data(), m.data() + m.size());
  return owning_array(std::move(values), {m.rows(), m.cols()});
}

}  // namespace

void bind_graph(py::module_& m) {
  py::class_<graph::Scan>(m, "Scan",
                          "One building: its viewpoints (file order = the simulator's ix) and graph.")
      .def_static("load", &graph::Scan::load, py::arg("file"), "Loads a <scan>_connectivity.json file.")
      .def_property_readonly("name", &graph::Scan::name)
      .def("__len__", &graph::Scan::size)
      .def_property_readonly("viewpoint_ids",
                             [](const graph::Scan& s) {
                               py::list out(s.size());
                               for (VertexId v = 0; v < s.size(); ++v) out[v] = py::str(s.viewpoint_id(v));
                               return out;
                             })
      .def("__contains__", [](const graph::Scan& s, const std::string& id) { return s.find(id).has_value(); })
      .def("index", &graph::Scan::index, py::arg("viewpoint"), "The ix of a viewpoint id.")
      .def(
          "viewpoint_id", [](const graph::Scan& s, py::handle v) { return s.viewpoint_id(vertex_of(s, v)); },
          py::arg("ix"))
      .def(
          "included", [](const graph::Scan& s, py::handle v) { return s.included(vertex_of(s, v)); },
          py::arg("viewpoint"))
      .def(
          "is_node", [](const graph::Scan& s, py::handle v) { return s.is_node(vertex_of(s, v)); },
          py::arg("viewpoint"))
      .def(
          "position",
          [](const graph::Scan& s, py::handle v) {
            const auto& p = s.position(vertex_of(s, v));
            return py::make_tuple(p.x(), p.y(), p.z());
          },
          py::arg("viewpoint"), "Camera position (x, y, z) in metres, from the JSON decimals.")
      .def(
          "neighbors",
          [](const graph::Scan& s, py::handle v) { return viewpoint_ids(s, s.neighbors(vertex_of(s, v))); },
          py::arg("viewpoint"), "Neighbour ids in ascending ix order.")
      .def(
          "edge_length",
          [](const graph::Scan& s, py::handle a, py::handle b) {
            return s.edge_length(vertex_of(s, a), vertex_of(s, b));
          },
          py::arg("a"), py::arg("b"))
      .def_property_readonly("num_included", &graph::Scan::num_included)
      .def_property_readonly("num_nodes", &graph::Scan::num_nodes)
      .def_property_readonly("num_edges", &graph::Scan::num_edges)
      .def("__repr__", [](const graph::Scan& s) {
        return fmt::format("<avln.Scan {}: {} viewpoints, {} edges>", s.name(), s.size(), s.num_edges());
      });

  py::class_<Paths>(
      m, "ShortestPaths",
      "All-pairs shortest paths of one scan (source-rooted, networkx's ties); viewpoints by id or ix.")
      .def_property_readonly(
          "scan", [](const Paths& p) { return p.scan; }, py::return_value_policy::reference)
      .def(
          "distance",
          [](const Paths& p, py::handle a, py::handle b) {
            return p.paths->distance(vertex_of(*p.scan, a), vertex_of(*p.scan, b));
          },
          py::arg("a"), py::arg("b"), "d(a, b) in metres; inf when unreachable.")
      .def(
          "path",
          [](const Paths& p, py::handle a, py::handle b) {
            const auto walk = p.paths->path(vertex_of(*p.scan, a), vertex_of(*p.scan, b));
            return viewpoint_ids(*p.scan, walk);
          },
          py::arg("a"), py::arg("b"), "The shortest path, both ends included; avln.Error when unreachable.")
      .def(
          "next_hop",
          [](const Paths& p, py::handle a, py::handle b) -> py::object {
            const VertexId hop = p.paths->next_hop(vertex_of(*p.scan, a), vertex_of(*p.scan, b));
            if (hop == graph::kNoVertex) return py::none();
            return py::str(p.scan->viewpoint_id(hop));
          },
          py::arg("a"), py::arg("goal"),
          "Second viewpoint of path(a, goal); goal when a == goal; None if unreachable.")
      .def(
          "distances",
          [](py::object self, py::handle a) {
            const Paths& p = self.cast<const Paths&>();
            const double* row = p.paths->distances_from(vertex_of(*p.scan, a));
            return readonly_view(row, {static_cast<py::ssize_t>(p.paths->size())}, self);
          },
          py::arg("a"), "d(a, v) for every ix v: a read-only float64 view of the table (no copy).");

  py::enum_<graph::Distances>(m, "Distances")
      .value("all", graph::Distances::all)
      .value("on_demand", graph::Distances::on_demand)
      .value("all_and_trees", graph::Distances::all_and_trees);
  py::class_<graph::ScanSet>(m, "ScanSet", "The scans of a connectivity folder with their shortest paths.")
      .def_static("load", &graph::ScanSet::load, py::arg("directory"),
                  py::arg("scans") = std::vector<std::string>{}, py::arg("threads") = 0u,
                  py::arg("distances") = graph::Distances::all,
                  "Loads the scans named (default: scans.txt, else every connectivity file).")
      .def("__len__", &graph::ScanSet::size)
      .def("__contains__", &graph::ScanSet::contains)
      .def_property_readonly("names",
                             [](const graph::ScanSet& s) {
                               py::list out(s.size());
                               for (std::size_t i = 0; i < s.size(); ++i)
                                 out[i] = py::str(s.scan_at(i).name());
                               return out;
                             })
      .def_property_readonly("directory", &graph::ScanSet::directory)
      .def("scan", &graph::ScanSet::scan, py::arg("name"), py::return_value_policy::reference_internal)
      .def("__getitem__", &graph::ScanSet::scan, py::arg("name"), py::return_value_policy::reference_internal)
      .def(
          "paths",
          [](const graph::ScanSet& s, const std::string& name) {
            return Paths{&s.scan(name), &s.paths(name)};
          },
          py::arg("name"), py::keep_alive<0, 1>());

  py::class_<graph::Episode>(m, "Episode", "One instruction of an R2R path record.")
      .def_readonly("instr_id", &graph::Episode::instr_id)
      .def_readonly("path_id", &graph::Episode::path_id)
      .def_readonly("instruction_index", &graph::Episode::instruction_index)
      .def_readonly("scan", &graph::Episode::scan)
      .def_readonly("path", &graph::Episode::path)
      .def_readonly("heading", &graph::Episode::heading)
      .def_readonly("instruction", &graph::Episode::instruction)
      .def_property_readonly("start", &graph::Episode::start)
      .def_property_readonly("goal", &graph::Episode::goal)
      .def_property_readonly("has_goal", &graph::Episode::has_goal)
      .def("__repr__", [](const graph::Episode& e) {
        return fmt::format("<avln.Episode {} in {}>", e.instr_id, e.scan);
      });

  py::class_<graph::Dataset>(m, "Dataset", "An R2R-format file: path records expanded into episodes.")
      .def_static("load", &graph::Dataset::load, py::arg("file"))
      .def_static("parse", &graph::Dataset::parse, py::arg("json"), py::arg("source") = "dataset")
      .def_property_readonly("source", &graph::Dataset::source)
      .def_property_readonly("episodes", &graph::Dataset::episodes)
      .def("__len__", [](const graph::Dataset& d) { return d.episodes().size(); })
      .def("scans", &graph::Dataset::scans)
      .def("validate", &graph::Dataset::validate, py::arg("scans"));

  py::class_<graph::Candidate>(m, "Candidate",
                               "EnvDrop's navigable candidate of a viewpoint (docs/conventions.md 2.6).")
      .def_readonly("ix", &graph::Candidate::viewpoint)
      .def_readonly("point_id", &graph::Candidate::point_id)
      .def_readonly("nav_index", &graph::Candidate::nav_index)
      .def_readonly("heading", &graph::Candidate::heading)
      .def_readonly("elevation", &graph::Candidate::elevation)
      .def_readonly("absolute_heading", &graph::Candidate::absolute_heading)
      .def_readonly("angular_distance", &graph::Candidate::angular_distance)
      .def_readonly("distance", &graph::Candidate::distance);
  m.def(
      "panorama_candidates",
      [](const graph::Scan& scan, py::handle v, int agent_view) {
        return graph::panorama_candidates(scan, vertex_of(scan, v), agent_view);
      },
      py::arg("scan"), py::arg("viewpoint"), py::arg("agent_view"));
  m.def(
      "angle_feature",
      [](double heading, double elevation, int size) {
        auto values = graph::angle_feature(heading, elevation, size);
        const auto n = static_cast<py::ssize_t>(values.size());
        return owning_array(std::move(values), {n});
      },
      py::arg("heading"), py::arg("elevation"), py::arg("size") = graph::kAngleFeatureSize);
  m.def("view_heading", &graph::view_heading, py::arg("view"));
  m.def("view_elevation", &graph::view_elevation, py::arg("view"));
  m.def("normalize_heading", &graph::normalize_heading, py::arg("heading"));
  m.def("view_index", &graph::view_index, py::arg("heading"), py::arg("elevation"));

  py::class_<graph::Observations>(m, "Observations", "Per-viewpoint 36 x D view features.")
      .def_property_readonly("dim", &graph::Observations::dim)
      .def("has", &graph::Observations::has, py::arg("scan"), py::arg("viewpoint"))
      .def(
          "views",
          [](const graph::Observations& o, const std::string& scan, const std::string& viewpoint) {
            return feature_matrix(o.views(scan, viewpoint));
          },
          py::arg("scan"), py::arg("viewpoint"), "A new 36 x D float32 array.");
  py::class_<graph::FeatureCache, graph::Observations>(
      m, "FeatureCache", "The memory-mapped CNN feature cache (feature_cache.hpp).")
      .def_static("open", &graph::FeatureCache::open, py::arg("file"))
      .def_static(
          "build",
          [](const std::filesystem::path& tsv, const std::filesystem::path& cache, std::size_t dim,
             bool float16) {
            return graph::build_feature_cache(
                tsv, cache, dim, float16 ? graph::FeatureType::float16 : graph::FeatureType::float32);
          },
          py::arg("tsv"), py::arg("cache"), py::arg("dim") = 2048, py::arg("float16") = false,
          "Builds a cache from a feature TSV; returns the row count.")
      .def_property_readonly(
          "float16", [](const graph::FeatureCache& c) { return c.type() == graph::FeatureType::float16; })
      .def("__len__", &graph::FeatureCache::size)
      .def(
          "views",
          [](py::object self, const std::string& scan, const std::string& viewpoint) -> py::array {
            const auto& cache = self.cast<const graph::FeatureCache&>();
            const auto mapped = cache.mapped_views(scan, viewpoint);
            const auto rows = static_cast<py::ssize_t>(graph::kViewCount);
            const auto cols = static_cast<py::ssize_t>(cache.dim());
            if (!mapped.empty()) return readonly_view(mapped.data(), {rows, cols}, self);
            return feature_matrix(cache.views(scan, viewpoint));
          },
          py::arg("scan"), py::arg("viewpoint"),
          "36 x D float32: a read-only view of the mapped file for a float32 cache (no copy), a new array "
          "for float16.");
  py::class_<graph::ObjectObservations, graph::Observations>(
      m, "ObjectObservations", "Object-annotation features from REVERIE BBox files.")
      .def_static(
          "load",
          [](const std::filesystem::path& dir, const graph::ScanSet& scans, bool binary,
             std::size_t min_count, bool allow_missing) {
            graph::ObjectEncoding encoding;
            encoding.weight = binary ? graph::ObjectWeight::binary : graph::ObjectWeight::area_fraction;
            encoding.min_count = min_count;
            encoding.allow_missing = allow_missing;
            return graph::ObjectObservations::load(dir, scans, encoding);
          },
          py::arg("directory"), py::arg("scans"), py::arg("binary") = false, py::arg("min_count") = 1,
          py::arg("allow_missing") = false)
      .def_property_readonly("vocabulary", &graph::ObjectObservations::vocabulary)
      .def("__len__", &graph::ObjectObservations::size);

  m.def(
      "synthesize",
      [](const std::filesystem::path& out, std::uint64_t seed, int houses, int unseen,
         int train_paths_per_house, int val_seen_paths_per_house, int val_unseen_paths_per_house,
         int test_paths_per_house) {
        graph::SyntheticWorldOptions options;
        options.seed = seed;
        options.houses = houses;
        options.unseen_houses = unseen;
        options.train_paths_per_house = train_paths_per_house;
        options.val_seen_paths_per_house = val_seen_paths_per_house;
        options.val_unseen_paths_per_house = val_unseen_paths_per_house;
        options.test_paths_per_house = test_paths_per_house;
        const auto world = graph::SyntheticWorld::generate(options);
        world.write(out);
        const auto& s = world.summary();
        py::dict summary;
        summary["houses"] = s.houses;
        summary["unseen_houses"] = s.unseen_houses;
        summary["viewpoints"] = s.viewpoints;
        summary["edges"] = s.edges;
        summary["objects"] = s.objects;
        summary["paths"] = s.paths;
        summary["instructions"] = s.instructions;
        summary["train_scans"] = world.train_scans();
        summary["unseen_scans"] = world.unseen_scans();
        return summary;
      },
      py::arg("out"), py::arg("seed") = 1, py::arg("houses") = 12, py::arg("unseen") = 4,
      py::arg("train_paths_per_house") = 25, py::arg("val_seen_paths_per_house") = 4,
      py::arg("val_unseen_paths_per_house") = 10, py::arg("test_paths_per_house") = 10,
      "Writes the seeded synthetic world (the real formats) under `out`; returns its summary.");
}

}  // namespace avln::python
