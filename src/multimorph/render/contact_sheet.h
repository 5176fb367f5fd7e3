#pragma once
//! Contact sheets of a compatible set: many blends in one picture, each tile labelled with its
//! weights. All tiles share one camera framing (the set's union bounding box), so sizes compare.
#include <string>
#include <vector>

#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"

namespace mm {

//! The largest sheet: 100 megapixels (300 MB of pixels, 10000 × 10000), and 65535 pixels a side
//! (PNG's readers' common limit).
inline constexpr double kMaxSheetPixels = 1e8;

//! How a sheet's tiles are framed: one box around every object (sizes compare), each tile around
//! its own shape (a small object among large ones stays visible), or automatic: common unless the
//! objects' bounding-box diagonals differ more than kSizeRatioWarning times, then each.
enum class SheetFrame { automatic, common, each };

//! The frame `frame` gives the tiles of `set`'s sheet: common or each (automatic resolved).
[[nodiscard]] SheetFrame sheet_frame(const CompatibleSet& set, SheetFrame frame);

struct SheetOptions {
  RenderOptions tile{.width = 256, .height = 256};  //!< one tile (its frame is set by the sheet)
  int grid = 5;        //!< polygon: K × K cells over the polygon's bounding box; pairs: K steps 0 → 1
  BlendOptions blend;  //!< how weights become shapes (weights of a space sum to 1, so any mode)
  PolygonCoordinates coordinates = PolygonCoordinates::wachspress;
  bool labels = true;  //!< weights printed on each tile
  SheetFrame frame = SheetFrame::automatic;
  Color label_color{40, 40, 40};
};

//! The n-gon morphing space (n = set.num_objects() ≥ 3, morphing_polygon(n)) as a K × K grid of
//! cells over the polygon's bounding box, laid out as the polygon: a cell whose centre is inside
//! shows the blend at its centre, a cell holding a polygon vertex shows that object alone (so
//! every object appears), other cells stay background. For n = 2 this is pairs_sheet.
//! Image: K·tile.width × K·tile.height.
//! \throw InvalidInput for fewer than 2 objects, K < 3 (K < 2 for n = 2), a sheet beyond
//! kMaxSheetPixels (before any work), options as render.
[[nodiscard]] Image polygon_sheet(const CompatibleSet& set, const SheetOptions& options = {});

//! One row per pair (i, j), i < j, in order (0,1), (0,2), ..., of K tiles from object i alone
//! (weights 1, 0) to object j alone (0, 1) in equal steps.
//! Image: K·tile.width × (n(n−1)/2)·tile.height.
//! \throw InvalidInput for fewer than 2 objects, K < 2, a sheet beyond kMaxSheetPixels, options
//! as render.
[[nodiscard]] Image pairs_sheet(const CompatibleSet& set, const SheetOptions& options = {});

//! One tile of a labelled sheet: a mesh and the lines printed on it (top left).
struct LabelledTile {
  TriMesh mesh;
  std::vector<std::string> label;
};

//! Rows of labelled tiles, e.g. an original and its remeshes with their errors. Each row is framed
//! by the box of its own tiles (one scale per row, so tiles of one row compare); a row shorter
//! than the longest leaves background. options.tile is the tile, options.label_color the text
//! (options.labels false: none); grid, blend and coordinates are not used.
//! Image: (longest row) · tile.width × rows · tile.height.
//! \throw InvalidInput for no rows or an empty one, a sheet beyond kMaxSheetPixels, options as
//! render; TopologyError as render.
[[nodiscard]] Image labelled_sheet(const std::vector<std::vector<LabelledTile>>& rows,
                                   const SheetOptions& options = {});

}  // namespace mm
