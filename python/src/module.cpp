// The `avln._avln` extension module: bindings of the graph, evaluation and planners layers. The Python
// packages `avln` (python/avln/__init__.py) and `MatterSim` (python/MatterSim.py) are thin layers on it.
#include <pybind11/pybind11.h>

#include <avln/graph/error.hpp>

#include "bindings.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_avln, m) {
  m.doc() = "avln bindings (see docs/python.md); use the `avln` and `MatterSim` modules.";
  // avln.Error: every avln::Error (all layers), with the same one-line message and its parts as
  // attributes `file` and `item`. Leaked on purpose: it lives as long as the interpreter.
  static PyObject* const error_type = [&] {
    py::exception<avln::Error> type(m, "Error", PyExc_RuntimeError);
    type.attr("__doc__") = "An avln error: str() is the one-line message; .file and .item name its parts.";
    return type.inc_ref().ptr();
  }();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const avln::Error& e) {
      py::object error = py::reinterpret_borrow<py::object>(error_type)(e.what());
      error.attr("file") = e.file();
      error.attr("item") = e.item();
      PyErr_SetObject(error_type, error.ptr());
    }
  });
  avln::python::bind_graph(m);
  avln::python::bind_mattersim(m);
  avln::python::bind_evaluation(m);
  avln::python::bind_planners(m);
}
