#pragma once
//! The thesis's test objects, made in code at adjustable resolution.
//!
//! Every shape is a closed, manifold, single-component triangle mesh, genus 0 except `torus`
//! (genus 1, the error case), with counter-clockwise faces seen from outside (positive volume),
//! no degenerate triangles and no unused vertices. Shapes are about one unit across (the hose is
//! long and thin), centred on the origin (bounding-box centre), with +y up (the axis of the
//! surfaces of revolution).
//!
//! Resolution: edges are about 1/resolution long, so resolution is roughly the number of edges
//! along a shape's largest side and the vertex count grows with its square (sphere: 10 f^2 + 2
//! vertices, f = round(0.55 resolution); resolution 32 gives about 3 000, 256 about 200 000).
//! Exceptions: `cube` has a resolution x resolution grid on each face; `hose` has `resolution`
//! segments around its tube and equilateral rings along it.
#include <string>
#include <string_view>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

struct ShapeOptions {
  //! In [shape_min_resolution(name), 2048]; see the header comment for what it counts per shape.
  int resolution = 32;
};

//! Names of all built-in shapes, in a fixed order (torus last; it is the genus-1 error case):
//! sphere, cube, cylinder, cone, capsule, bowling_pin, hose, wine_glass, mushroom, prism,
//! decahedron, letter_g, hammer, two_cylinder, torus.
[[nodiscard]] const std::vector<std::string>& shape_names();

//! The smallest resolution `name` accepts: 3, except wine_glass 8 (coarser, its thin walls would
//! cut through each other). \throw InvalidInput for an unknown name.
[[nodiscard]] int shape_min_resolution(std::string_view name);

//! The built-in shape `name` at `options.resolution`. Deterministic.
//! \throw InvalidInput for an unknown name (the message lists the names) or a resolution outside
//! [shape_min_resolution(name), 2048].
[[nodiscard]] TriMesh make_shape(std::string_view name, const ShapeOptions& options = {});

}  // namespace mm
