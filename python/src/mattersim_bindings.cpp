// Bindings of graph::DiscreteMotion, and the simulator-shaped state objects (MatterSim's attribute names)
// that python/MatterSim.py returns from getState().
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/operators.h>
#include <pybind11/stl.h>

#include <avln/graph/discrete_motion.hpp>
#include <numbers>
#include <string>

#include "bindings.hpp"

namespace avln::python {

namespace {

// MatterSim's ViewPoint and SimState as struct sequences (named tuples made in C): built with a few C
// calls and read through plain member descriptors, as fast as the attributes of a Python object, which
// matters because environment code reads them many times per step. Their types are made once, at import.
PyStructSequence_Field viewpoint_fields[] = {
    {"viewpointId", "viewpoint id"},
    {"ix", "index in the connectivity file"},
    {"x", "position (float32 value), metres"},
    {"y", nullptr},
    {"z", nullptr},
    {"rel_heading", "heading relative to the camera, (-pi, pi], positive to the right"},
    {"rel_elevation", "elevation relative to the camera"},
    {"rel_distance", "distance, metres"},
    {nullptr, nullptr}};
PyStructSequence_Desc viewpoint_desc = {"MatterSim.ViewPoint", "MatterSim's ViewPoint.", viewpoint_fields, 8};
PyStructSequence_Field state_fields[] = {{"scanId", nullptr},
                                         {"step", "makeAction calls since newEpisode"},
                                         {"location", "the current ViewPoint (zero relative angles)"},
                                         {"heading", "snapped, [0, 2pi)"},
                                         {"elevation", "snapped: -pi/6, 0 or pi/6"},
                                         {"viewIndex", "12 * elevation row + heading step"},
                                         {"navigableLocations", "list of ViewPoint, the current one first"},
                                         {nullptr, nullptr}};
PyStructSequence_Desc state_desc = {"MatterSim.SimState", "MatterSim's SimState, without images.",
                                    state_fields, 7};

PyTypeObject* viewpoint_type = nullptr;
PyTypeObject* state_type = nullptr;

// Sets item i of a struct sequence, stealing the reference.
void set_item(PyObject* seq, Py_ssize_t i, py::object value) {
  PyStructSequence_SetItem(seq, i, value.release().ptr());
}

py::object new_struct(PyTypeObject* type) {
  PyObject* obj = PyStructSequence_New(type);
  if (!obj) throw py::error_already_set();
  return py::reinterpret_steal<py::object>(obj);
}

// The MatterSim view of one scan's motion model: the viewpoint ids as Python strings made once.
class MatterSimScan {
 public:
  explicit MatterSimScan(const graph::DiscreteMotion& motion)
      : motion_(&motion), name_(motion.scan().name()) {
    const graph::Scan& scan = motion.scan();
    ids_.reserve(scan.size());
    for (graph::VertexId v = 0; v < scan.size(); ++v) ids_.emplace_back(scan.viewpoint_id(v));
  }

  py::object state(const graph::SimState& s) const {
    const auto nav = motion_->navigable(s);
    py::list locations(nav.size());
    for (std::size_t i = 0; i < nav.size(); ++i) locations[i] = view_point(nav[i]);
    py::object out = new_struct(state_type);
    set_item(out.ptr(), 0, name_);
    set_item(out.ptr(), 1, py::int_(s.step));
    set_item(out.ptr(), 2, locations[0]);
    set_item(out.ptr(), 3, py::float_(s.heading));
    set_item(out.ptr(), 4, py::float_(s.elevation));
    set_item(out.ptr(), 5, py::int_(s.view_index));
    set_item(out.ptr(), 6, std::move(locations));
    return out;
  }

  py::object view_point(const graph::NavigableLocation& loc) const {
    const auto& p = motion_->scan().position_f32(loc.viewpoint);
    py::object out = new_struct(viewpoint_type);
    set_item(out.ptr(), 0, ids_[loc.viewpoint]);
    set_item(out.ptr(), 1, py::int_(loc.viewpoint));
    set_item(out.ptr(), 2, py::float_(p.x()));
    set_item(out.ptr(), 3, py::float_(p.y()));
    set_item(out.ptr(), 4, py::float_(p.z()));
    set_item(out.ptr(), 5, py::float_(loc.rel_heading));
    set_item(out.ptr(), 6, py::float_(loc.rel_elevation));
    set_item(out.ptr(), 7, py::float_(loc.rel_distance));
    return out;
  }

 private:
  const graph::DiscreteMotion* motion_;
  py::str name_;
  std::vector<py::str> ids_;
};

}  // namespace

void bind_mattersim(py::module_& m) {
  py::class_<graph::SimState>(m, "SimState", "The discrete simulator's state (graph/discrete_motion.hpp).")
      .def_readonly("ix", &graph::SimState::viewpoint)
      .def_readonly("heading", &graph::SimState::heading)
      .def_readonly("elevation", &graph::SimState::elevation)
      .def_readonly("view_index", &graph::SimState::view_index)
      .def_readonly("step", &graph::SimState::step)
      .def(py::self == py::self)
      .def("__repr__", [](const graph::SimState& s) {
        return fmt::format("<avln.SimState ix {} heading {} elevation {} view {} step {}>", s.viewpoint,
                           s.heading, s.elevation, s.view_index, s.step);
      });
  py::class_<graph::NavigableLocation>(m, "NavigableLocation")
      .def_readonly("ix", &graph::NavigableLocation::viewpoint)
      .def_readonly("rel_heading", &graph::NavigableLocation::rel_heading)
      .def_readonly("rel_elevation", &graph::NavigableLocation::rel_elevation)
      .def_readonly("rel_distance", &graph::NavigableLocation::rel_distance);

  viewpoint_type = PyStructSequence_NewType(&viewpoint_desc);
  state_type = PyStructSequence_NewType(&state_desc);
  if (!viewpoint_type || !state_type) throw py::error_already_set();
  m.attr("ViewPoint") = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(viewpoint_type));
  m.attr("SimulatorState") = py::reinterpret_borrow<py::object>(reinterpret_cast<PyObject*>(state_type));
  py::class_<MatterSimScan>(m, "MatterSimScan", "MatterSim's states of one scan's DiscreteMotion.")
      .def(py::init<const graph::DiscreteMotion&>(), py::arg("motion"), py::keep_alive<1, 2>())
      .def("state", &MatterSimScan::state, py::arg("state"),
           "The state as MatterSim's getState() gives it (scanId, location, navigableLocations, ...).");

  py::class_<graph::DiscreteMotion>(
      m, "DiscreteMotion", "MatterSim's discretized-view motion on one scan (docs/conventions.md 2).")
      .def(py::init([](const graph::Scan& scan, int width, int height, double vfov, bool restricted) {
             graph::DiscreteMotion::Options options;
             options.width = width;
             options.height = height;
             options.vfov = vfov;
             options.restricted_navigation = restricted;
             return graph::DiscreteMotion(scan, options);
           }),
           py::arg("scan"), py::arg("width") = 640, py::arg("height") = 480,
           py::arg("vfov") = std::numbers::pi / 3, py::arg("restricted_navigation") = true,
           py::keep_alive<1, 2>())
      .def_property_readonly("scan", &graph::DiscreteMotion::scan,
                             py::return_value_policy::reference_internal)
      .def(
          "new_episode",
          [](const graph::DiscreteMotion& motion, py::handle viewpoint, double heading, double elevation) {
            return motion.new_episode(vertex_of(motion.scan(), viewpoint), heading, elevation);
          },
          py::arg("viewpoint"), py::arg("heading"), py::arg("elevation"))
      .def("navigable", &graph::DiscreteMotion::navigable, py::arg("state"))
      .def("make_action", &graph::DiscreteMotion::make_action, py::arg("state"), py::arg("index"),
           py::arg("heading"), py::arg("elevation"));
}

}  // namespace avln::python
