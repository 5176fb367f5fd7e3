#include "multimorph/render/contact_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "multimorph/blend/blender.h"
#include "multimorph/core/errors.h"
#include "multimorph/render/text.h"

namespace mm {
namespace {

// Lines of text at the top left of a tile, in the font size that suits the tile.
void draw_label(Image& tile, const std::vector<std::string>& lines, Color color) {
  const double pixels = std::clamp(tile.width / 22.0, 10.0, 24.0);
  const int margin = static_cast<int>(pixels / 3);
  int y = margin;
  for (const std::string& line : lines) {
    draw_text(tile, margin, y, line, color, pixels);
    y += line_height(pixels);
  }
}

// \throw InvalidInput when `columns` × `rows` tiles make a sheet beyond kMaxSheetPixels.
void check_sheet_size(double columns, double rows, const RenderOptions& tile) {
  const double width = columns * tile.width, height = rows * tile.height;
  if (width * height <= kMaxSheetPixels && width <= 65535 && height <= 65535) return;
  char what[200];
  std::snprintf(what, sizeof what,
                "a sheet of %.0f x %.0f tiles of %dx%d is %.0fx%.0f pixels, more than the limit of %.0f megapixels "
                "(65535 a side): fewer tiles (--grid) or smaller ones (--size)",
                columns, rows, tile.width, tile.height, width, height, kMaxSheetPixels / 1e6);
  throw InvalidInput(what);
}

}  // namespace

SheetFrame sheet_frame(const CompatibleSet& set, SheetFrame frame) {
  if (frame != SheetFrame::automatic) return frame;
  double small = std::numeric_limits<double>::infinity(), large = 0;
  for (int i = 0; i < set.num_objects(); ++i) {
    const double d = bounding_box(set.mesh(i)).diagonal();
    small = std::min(small, d);
    large = std::max(large, d);
  }
  return large > kSizeRatioWarning * small ? SheetFrame::each : SheetFrame::common;
}

namespace {

// Renders tiles one after another (each tile's pixels are parallel inside render()).
class TileRenderer {
 public:
  TileRenderer(const CompatibleSet& set, const SheetOptions& o)
      : set_(set), options_(o), blender_(set, {.blend = o.blend}) {
    if (set.num_objects() < 2) throw InvalidInput("a contact sheet needs a set of at least 2 objects");
    tile_ = o.tile;
    tile_.frame.reset();  // SheetFrame::each: every tile frames its own shape
    if (sheet_frame(set, o.frame) == SheetFrame::common) {
      BoundingBox box = bounding_box(set.mesh(0));
      for (int i = 1; i < set.num_objects(); ++i) box = union_box(box, bounding_box(set.mesh(i)));
      tile_.frame = box;
    }
  }
  [[nodiscard]] int tile_width() const { return tile_.width; }
  [[nodiscard]] int tile_height() const { return tile_.height; }

  void draw(Image& sheet, int column, int row, const std::vector<double>& weights) {
    blender_.set_weights(weights);
    Image tile = MeshRenderer(blender_.mesh(), nullptr, tile_.crease_angle_deg).render(tile_);
    if (options_.labels) {  // drawn on the tile, so a long label is clipped to it
      std::vector<std::string> lines;
      for (int i = 0; i < set_.num_objects(); ++i) {
        if (std::abs(weights[i]) < 0.005) continue;
        char value[32];
        std::snprintf(value, sizeof value, " %.2f", weights[i]);
        lines.push_back(set_.names[i] + value);
      }
      draw_label(tile, lines, options_.label_color);
    }
    blit(sheet, tile, column * tile_.width, row * tile_.height);
  }

 private:
  const CompatibleSet& set_;
  SheetOptions options_;
  Blender blender_;
  RenderOptions tile_;
};

std::vector<double> pair_weights(int n, int i, int j, double t) {
  std::vector<double> w(n, 0.0);
  w[i] = 1.0 - t;
  w[j] = t;
  return w;
}

}  // namespace

Image pairs_sheet(const CompatibleSet& set, const SheetOptions& o) {
  const int n = set.num_objects();
  if (n < 2) throw InvalidInput("a contact sheet needs a set of at least 2 objects");
  if (o.grid < 2) throw InvalidInput("--grid must be at least 2 for a pairs sheet");
  check_sheet_size(o.grid, n * (n - 1) / 2.0, o.tile);
  TileRenderer tiles(set, o);
  const int rows = n * (n - 1) / 2;
  Image sheet(o.grid * tiles.tile_width(), rows * tiles.tile_height(), o.tile.background);
  int row = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j, ++row)
      for (int c = 0; c < o.grid; ++c)
        tiles.draw(sheet, c, row, pair_weights(n, i, j, static_cast<double>(c) / (o.grid - 1)));
  return sheet;
}

Image polygon_sheet(const CompatibleSet& set, const SheetOptions& o) {
  const int n = set.num_objects();
  if (n == 2) return pairs_sheet(set, o);
  if (n < 2) throw InvalidInput("a contact sheet needs a set of at least 2 objects");
  if (o.grid < 3) throw InvalidInput("--grid must be at least 3 for a polygon sheet");
  check_sheet_size(o.grid, o.grid, o.tile);
  const int k = o.grid;
  const std::vector<Vec2> polygon = morphing_polygon(n);
  Vec2 lo = polygon[0], hi = polygon[0];
  for (const Vec2& q : polygon) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
  const Vec2 cell = (hi - lo) / k;
  auto cell_of = [&](const Vec2& q) {
    const int c = std::clamp(static_cast<int>(std::floor((q.x() - lo.x()) / cell.x())), 0, k - 1);
    const int r = std::clamp(static_cast<int>(std::floor((hi.y() - q.y()) / cell.y())), 0, k - 1);
    return std::pair{c, r};
  };
  // What each cell shows: -1 nothing, -2 its centre, i >= 0 object i alone.
  std::vector<int> content(static_cast<size_t>(k) * k, -1);
  const double tol = 1e-9;
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c) {
      const Vec2 centre(lo.x() + (c + 0.5) * cell.x(), hi.y() - (r + 0.5) * cell.y());
      if ((closest_point_in_polygon(polygon, centre) - centre).norm() <= tol) content[r * k + c] = -2;
    }
  for (int i = 0; i < n; ++i) {
    const auto [c, r] = cell_of(polygon[i]);
    if (content[r * k + c] < 0) content[r * k + c] = i;
  }
  TileRenderer tiles(set, o);
  Image sheet(k * tiles.tile_width(), k * tiles.tile_height(), o.tile.background);
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c) {
      const int what = content[r * k + c];
      if (what == -1) continue;
      std::vector<double> w(n, 0.0);
      if (what >= 0) {
        w[what] = 1.0;
      } else {
        const Vec2 centre(lo.x() + (c + 0.5) * cell.x(), hi.y() - (r + 0.5) * cell.y());
        w = polygon_weights(n, centre, {.coordinates = o.coordinates, .clamp = true}).weights;
      }
      tiles.draw(sheet, c, r, w);
    }
  return sheet;
}

Image labelled_sheet(const std::vector<std::vector<LabelledTile>>& rows, const SheetOptions& o) {
  if (rows.empty()) throw InvalidInput("a labelled sheet needs at least one row");
  size_t columns = 0;
  for (const auto& row : rows) {
    if (row.empty()) throw InvalidInput("a labelled sheet has an empty row");
    columns = std::max(columns, row.size());
  }
  check_sheet_size(static_cast<double>(columns), static_cast<double>(rows.size()), o.tile);
  Image sheet(static_cast<int>(columns) * o.tile.width, static_cast<int>(rows.size()) * o.tile.height,
              o.tile.background);
  for (size_t r = 0; r < rows.size(); ++r) {
    RenderOptions tile = o.tile;
    BoundingBox box = bounding_box(rows[r][0].mesh);
    for (const LabelledTile& t : rows[r]) box = union_box(box, bounding_box(t.mesh));
    tile.frame = box;
    for (size_t c = 0; c < rows[r].size(); ++c) {
      Image image = MeshRenderer(rows[r][c].mesh, nullptr, tile.crease_angle_deg).render(tile);
      if (o.labels) draw_label(image, rows[r][c].label, o.label_color);
      blit(sheet, image, static_cast<int>(c) * tile.width, static_cast<int>(r) * tile.height);
    }
  }
  return sheet;
}

}  // namespace mm
