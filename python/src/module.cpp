// The _multimorph extension: the library's public API for Python (python/multimorph re-exports it).
#include "bindings.h"

PYBIND11_MODULE(_multimorph, m) {
  m.doc() =
      "multimorph: multimorphing of closed triangle meshes. Vertices are float64 (n, 3) arrays, faces int32 or "
      "int64 (m, 3) arrays (counter-clockwise seen from outside); results are NumPy arrays.";
  m.attr("__version__") = MM_PYTHON_VERSION;
  mm::python::bind_errors(m);
  mm::python::bind_mesh(m);
  mm::python::bind_io(m);
  mm::python::bind_param(m);
  mm::python::bind_set(m);
  mm::python::bind_compat(m);
  mm::python::bind_weights(m);
  mm::python::bind_blend(m);
  mm::python::bind_anim(m);
  mm::python::bind_render(m);
  mm::python::bind_glyphs(m);
  mm::python::bind_bench(m);
}
