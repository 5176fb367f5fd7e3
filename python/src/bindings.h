#pragma once
// Pieces shared by the _multimorph extension's files: NumPy <-> library conversions (arrays.cpp),
// the report dictionaries (reports.cpp) and one bind_* per topic, each in its own file.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "multimorph/blend/blend.h"
#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/tri_mesh.h"
#include "multimorph/param/sphere_map.h"

namespace py = pybind11;

namespace mm::python {

//! A CompatibleSet as Python holds it: with the report of the make_compatible that made it, if one did.
struct PySet {
  CompatibleSet set;
  std::optional<CompatReport> report;
};

// ---- arrays.cpp: the NumPy conventions. Inputs: vertices float64 (n, 3), faces int32/int64 (m, 3),
// any strides (C order is read with one memcpy); lists are converted. Wrong dtype: TypeError, wrong
// shape: ValueError, both naming the argument and the shape expected. Outputs own their buffer.

//! #n x 3 positions from `array`; rows < 0: any count, else exactly `rows`.
std::vector<Vec3> positions_from(py::handle array, const std::string& name, long rows = -1);
//! #m x 3 triangles (indices not checked against a vertex count: the library reports those).
std::vector<Tri> triangles_from(py::handle array, const std::string& name);
TriMesh mesh_from(py::handle vertices, py::handle faces, const std::string& v_name = "V",
                  const std::string& f_name = "F");
//! A 1-D float64 vector of `size` entries (size < 0: any).
std::vector<double> doubles_from(py::handle values, const std::string& name, long size = -1);

//! (n, 3) float64 / (m, 3) int32 arrays that take over the vector's storage (no copy).
py::array_t<double> to_array(std::vector<Vec3>&& positions);
py::array_t<std::int32_t> to_array(std::vector<Tri>&& triangles);
py::array_t<double> to_array(std::vector<double>&& values);
//! (V, F) of a mesh.
py::tuple to_tuple(TriMesh&& mesh);

// ---- reports.cpp: the library's report structs as dicts (keys = the C++ member names).
py::dict to_dict(const SphereMapReport& report);
py::dict to_dict(const CompatReport& report);

// ---- the topics.
void bind_errors(py::module_& m);
void bind_mesh(py::module_& m);     // mesh.cpp: analyze, built-in shapes
void bind_io(py::module_& m);       // io.cpp: read_mesh, write_mesh, encode_mesh
void bind_param(py::module_& m);    // param.cpp: sphere_map
void bind_set(py::module_& m);      // compatible_set.cpp: CompatibleSet, read_set, write_set
void bind_compat(py::module_& m);   // compat.cpp: make_compatible
void bind_weights(py::module_& m);  // weights.cpp: polygon / tetra / polyhedron / csv weights
void bind_blend(py::module_& m);    // blend.cpp: blend, Blender
void bind_anim(py::module_& m);     // anim.cpp: Animation, write_animation, settings files
void bind_render(py::module_& m);   // render.cpp: render, write_image, encode_png
void bind_glyphs(py::module_& m);   // glyphs.cpp: glyphs (a table drawn as blended shapes)
void bind_bench(py::module_& m);    // bench.cpp: the C++ loop the Blender benchmark compares with

// ---- blend.cpp: what blend, Blender and render(set, ...) share.
//! Blend options from the keyword arguments; `base` an index or a name, masks None or {name: (V,) array},
//! inbetweens None or ["NAME=TARGET@W", ...] (mm::parse_inbetween), inbetween_path "linear" or "smooth".
BlendOptions blend_options_from(const CompatibleSet& set, const std::string& mode, py::handle base,
                                bool base_weight_counts, const std::string& method, py::handle masks,
                                py::handle inbetweens = py::none(), const std::string& inbetween_path = "linear");
//! #N weights from N numbers (in relative mode also N - 1, the base left out), a dict {name: weight}
//! (others 0), or a string as on the CLI ("0.25,0.75", "cube=0.25,G=0.5"); None: all 0 (the base).
std::vector<double> weights_from(py::handle weights, const CompatibleSet& set, const BlendOptions& options);

//! A Python callable as a ProgressCallback: called with the GIL held (from whichever thread the
//! library reports on); a Python exception it raises (or Ctrl-C) stops the library's call.
ProgressCallback progress_from(py::object callable);

}  // namespace mm::python
