#pragma once
//! The ways a user gives the weights of one blend — a list, a point of a morphing space, a record
//! of a data table (REFERENCE §4, §10) — resolved to one weight per object of a set. The tool's
//! --weights/--polygon/--tetra/--polyhedron/--csv and the viewer mean exactly this.
#include <string>
#include <variant>
#include <vector>

#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/compatible_set.h"

namespace mm {

//! "0.25,0.25,0.5" by position or "cube=0.25,G=0.5" by name (parse_weights); in relative mode a
//! positional list may leave out the base.
struct WeightList {
  std::string text;
};
//! A point of the 2D morphing space of the set's N objects (polygon_weights).
struct PolygonPoint {
  Vec2 point;
  MorphingSpaceOptions options;
};
//! A point of the 3D morphing space: the tetrahedron (N = 4) or a regular solid (polyhedron_weights).
struct PolyhedronPoint {
  Vec3 point;
  PolyhedronSpaceOptions options;
};
//! One record of a data table: one column per object, or per object other than the base in
//! relative mode ("-" for none; record_weights).
struct TableRecord {
  DataTable table;  //!< its source names it in the description
  int record = 0;
  std::vector<std::string> columns;
  DataWeightOptions options;
};
//! No weights: the base object alone (all weights 0 but the base's; mean mode needs none).
using WeightSource = std::variant<std::monostate, WeightList, PolygonPoint, PolyhedronPoint, TableRecord>;

struct ResolvedWeights {
  std::vector<double> weights;  //!< #N
  //! Where they came from, one line ("point (0.2, 0.1) in the 3-gon, wachspress coordinates"); empty
  //! for a list or none.
  std::string origin;
};

//! #N weights for `set` blended with `blend` (its mode and base decide how a short list is read).
//! \throw InvalidInput for values that do not fit the set (a wrong count, an unknown name or
//! column, a point outside the space without clamp).
[[nodiscard]] ResolvedWeights resolve_weights(const WeightSource& source, const CompatibleSet& set,
                                              const BlendOptions& blend);

//! "weights (MODE, base NAME): a=0.25 b=0.75", how the blend reads them (the base's weight
//! ignored in relative mode, all ignored in mean mode). `given`: false when the weights were not
//! given but defaulted (mean mode then says "every object 1/N", the others "none given: B (the
//! base) alone").
[[nodiscard]] std::string describe_weights(const CompatibleSet& set, const BlendOptions& blend,
                                           const std::vector<double>& weights, bool given);

//! An in-between given as `NAME=TARGET@W` (`--inbetween`): object NAME of `set` is object TARGET's
//! shape at weight W. \throw InvalidInput for another form, an unknown name, W not a number in
//! (0, 1) (the rest is checked where it is used: apply_inbetweens).
[[nodiscard]] Inbetween parse_inbetween(std::string_view text, const CompatibleSet& set);

}  // namespace mm
