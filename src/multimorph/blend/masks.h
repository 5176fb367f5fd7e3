#pragma once
//! Vertex masks (Blender's vertex groups, 3ds Max's Use_Selection): which vertices a target may
//! move and how much (BlendOptions::masks).
#include <filesystem>
#include <string_view>
#include <utility>
#include <vector>

#include "multimorph/core/tri_mesh.h"

namespace mm {

enum class Falloff { linear, smooth };

//! A selection of vertices with weights, widened by a falloff: vertices within `radius` (edge-path
//! distance on the base mesh, so the mask does not leak across a gap to a neighbouring finger)
//! of a selected vertex s get weight(s) · f(1 − distance/radius), f(t) = t (linear) or
//! t²(3 − 2t) (smooth); a vertex takes the largest value any selected vertex gives it.
struct MaskSpec {
  std::vector<std::pair<int, double>> selection;  //!< (vertex, weight in [0, 1])
  double radius = 0.0;                            //!< 0: no falloff
  Falloff falloff = Falloff::smooth;
};

//! #V mask values of `spec` on `base`. \throw InvalidInput for a vertex out of range, a weight
//! outside [0, 1], a negative or non-finite radius.
[[nodiscard]] std::vector<double> vertex_mask(const TriMesh& base, const MaskSpec& spec);

//! Parses a mask file. Format (text, '#' starts a comment, blank lines ignored):
//!   falloff RADIUS [linear|smooth]   optional, at most once
//!   INDEX [WEIGHT]                   a selected vertex (0-based), weight 1 when omitted
//! Vertices not selected (and beyond the falloff) get 0.
//! \throw IoError "<source>:<line>: <problem>" for a malformed line.
[[nodiscard]] MaskSpec parse_mask(std::string_view text, std::string_view source);
//! \throw IoError as parse_mask, or when the file cannot be read.
[[nodiscard]] MaskSpec read_mask(const std::filesystem::path& path);

}  // namespace mm
