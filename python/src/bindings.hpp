// Shared pieces of the `avln._avln` extension module: the binding functions of each layer and the
// conversions they have in common.
#pragma once

#include <pybind11/pybind11.h>

#include <avln/graph/scan.hpp>

namespace avln::python {

namespace py = pybind11;

void bind_graph(py::module_& m);
void bind_mattersim(py::module_& m);
void bind_evaluation(py::module_& m);
void bind_planners(py::module_& m);

// A viewpoint given from Python as its id (str) or its index (int). Throws graph::Error naming the scan
// for an unknown id or an index out of range.
graph::VertexId vertex_of(const graph::Scan& scan, const py::handle& viewpoint);

}  // namespace avln::python
