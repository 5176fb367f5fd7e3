// One mesh: what analyze() says about it, and the built-in shapes.
#include "bindings.h"
#include "multimorph/core/validate.h"
#include "multimorph/shapes/shapes.h"

namespace mm::python {

void bind_mesh(py::module_& m) {
  m.def(
      "analyze",
      [](py::handle V, py::handle F) {
        const TriMesh mesh = mesh_from(V, F);
        const MeshReport r = analyze(mesh);
        py::dict d;
        d["num_vertices"] = r.num_vertices, d["num_faces"] = r.num_faces, d["num_edges"] = r.num_edges;
        d["invalid_faces"] = r.invalid_faces, d["nonfinite_vertices"] = r.nonfinite_vertices;
        d["unused_vertices"] = r.unused_vertices, d["degenerate_faces"] = r.degenerate_faces;
        d["duplicate_faces"] = r.duplicate_faces, d["boundary_edges"] = r.boundary_edges;
        d["boundary_loops"] = r.boundary_loops, d["nonmanifold_edges"] = r.nonmanifold_edges;
        d["nonmanifold_vertices"] = r.nonmanifold_vertices, d["components"] = r.components;
        d["consistently_oriented"] = r.consistently_oriented, d["orientable"] = r.orientable;
        d["euler_characteristic"] = r.euler_characteristic, d["genus"] = r.genus;
        d["box_min"] = py::make_tuple(r.box.min.x(), r.box.min.y(), r.box.min.z());
        d["box_max"] = py::make_tuple(r.box.max.x(), r.box.max.y(), r.box.max.z());
        d["diagonal"] = r.box.diagonal(), d["area"] = r.area, d["volume"] = r.volume;
        d["closed"] = r.closed(), d["manifold"] = r.manifold(), d["morphable"] = r.morphable();
        d["blockers"] = r.blockers(), d["warnings"] = r.warnings();
        return d;
      },
      py::arg("V"), py::arg("F"),
      "What `multimorph info` reports about a mesh (mm::analyze), as a dict: counts (num_vertices, num_faces, "
      "num_edges, invalid_faces, nonfinite_vertices, unused_vertices, degenerate_faces, duplicate_faces, "
      "boundary_edges, boundary_loops, nonmanifold_edges, nonmanifold_vertices, components), orientation "
      "(consistently_oriented, orientable), euler_characteristic, genus (-1 when undefined), box_min, box_max, "
      "diagonal, area, volume (signed), closed, manifold, morphable (what a sphere map needs), blockers (why not, "
      "most fundamental first) and warnings.");

  m.def("shape_names", &shape_names,
        "Names of the built-in shapes, in a fixed order (torus last: genus 1, the error case).");
  m.def(
      "make_shape",
      [](const std::string& name, int resolution) { return to_tuple(make_shape(name, {.resolution = resolution})); },
      py::arg("name"), py::arg("resolution") = ShapeOptions{}.resolution,
      "The built-in shape `name` as (V, F) (mm::make_shape): closed, manifold, about one unit across, +y up; edges "
      "about 1/resolution long. Raises InvalidInput for an unknown name or a resolution out of range.");
}

}  // namespace mm::python
