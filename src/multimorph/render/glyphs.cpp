// Glyphs: a table of data as a page of blended shapes (glyphs.h).
#include "multimorph/render/glyphs.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "multimorph/core/errors.h"
#include "multimorph/render/text.h"

namespace mm {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

std::vector<std::string> split(std::string_view text, char sep) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(sep, start);
    parts.emplace_back(trim(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start)));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

std::string number_text(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.4g", v);
  return s;
}

}  // namespace

std::vector<GlyphAttribute> parse_glyph_attributes(std::string_view text) {
  if (trim(text).empty()) throw InvalidInput("no attributes: give COL=OBJECT,... (a column and the object showing it)");
  std::vector<GlyphAttribute> out;
  for (const std::string& part : split(text, ',')) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == part.size())
      throw InvalidInput("attribute '" + part + "' is not COL=OBJECT (a column of the table and an object of the set)");
    out.push_back({std::string(trim(std::string_view(part).substr(0, eq))),
                   std::string(trim(std::string_view(part).substr(eq + 1)))});
  }
  return out;
}

GlyphLayout parse_glyph_layout(std::string_view text) {
  if (text == "grid") return GridLayout{};
  if (text.starts_with("xy:")) {
    const std::vector<std::string> xy = split(text.substr(3), ',');
    if (xy.size() == 2 && !xy[0].empty() && !xy[1].empty()) return ScatterLayout{.x_column = xy[0], .y_column = xy[1]};
  }
  throw InvalidInput("layout '" + std::string(text) + "' is not grid or xy:XCOL,YCOL");
}

// ---------------------------------------------------------------------------------------------
// Planning the page

namespace {

constexpr int kMargin = 16, kGap = 8, kCaptionGap = 4;

int column_index(const DataTable& table, const std::string& name, const char* what) {
  const auto it = std::find(table.columns.begin(), table.columns.end(), name);
  if (it != table.columns.end()) return static_cast<int>(it - table.columns.begin());
  std::string known;
  for (const std::string& c : table.columns) known += (known.empty() ? "" : ", ") + c;
  throw InvalidInput(table.source + ": no column '" + name + "' (" + what + "; columns: " + known + ")");
}

// The longest prefix of `text` (whole UTF-8 characters) that fits `width` pixels, with "…" when cut.
std::string fit_text(const std::string& text, double pixels, int width) {
  if (text_width(text, pixels) <= width) return text;
  std::string cut = text;
  while (!cut.empty()) {
    do cut.pop_back();
    while (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0x80);
    if (!cut.empty() && (static_cast<unsigned char>(cut.back()) & 0xC0) == 0xC0) cut.pop_back();  // a lead byte
    if (text_width(cut + "\u2026", pixels) <= width) return cut + "\u2026";
  }
  return "";
}

// One column's raw numbers. \throw InvalidInput naming the row and column of a cell that is not one.
std::vector<double> raw_column(const DataTable& table, const std::string& column) {
  std::vector<double> v;
  for (const auto& w : table_weights(table, {column}, {.normalization = Normalization::none}).weights)
    v.push_back(w[0]);
  return v;
}

// Record numbers sorted by a column: by number where every cell is one, else by text; ties keep
// the table's order.
std::vector<int> sorted_records(const DataTable& table, const std::string& column) {
  const int c = column_index(table, column, "--sort");
  std::vector<int> order(table.records.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> numbers;
  try {
    numbers = raw_column(table, column);
  } catch (const InvalidInput&) {  // a text column
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return table.records[a][c] < table.records[b][c]; });
    return order;
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return numbers[a] < numbers[b]; });
  return order;
}

// The box around every tile's blend: one frame, so that every glyph is seen by the same camera.
BoundingBox common_frame(const CompatibleSet& set, const std::vector<GlyphTile>& tiles, const BlendOptions& blend) {
  const PreparedBlend blender(set, blend);
  std::vector<BoundingBox> boxes(tiles.size());
  tbb::parallel_for(size_t{0}, tiles.size(), [&](size_t i) {
    boxes[i] = bounding_box(TriMesh{blender.positions(tiles[i].weights), {}});
  });
  BoundingBox box = boxes.at(0);
  for (const BoundingBox& b : boxes) box = union_box(box, b);  // min and max are exact: any order
  return box;
}

void check_page_size(double width, double height) {
  if (width * height <= kMaxGlyphPagePixels && width <= 32768 && height <= 32768) return;
  char what[200];
  std::snprintf(what, sizeof what,
                "a page of %.0fx%.0f pixels is more than the limit of %.0f megapixels (32768 a side): smaller "
                "glyphs (--size), fewer records or a smaller plot area (--page)",
                width, height, kMaxGlyphPagePixels / 1e6);
  throw InvalidInput(what);
}

// The page planned in steps, top to bottom: a cursor `y` moves down as each part is placed.
class PagePlanner {
 public:
  PagePlanner(const CompatibleSet& set, const DataTable& table, const GlyphOptions& o)
      : set_(set), table_(table), o_(o) {
    const int nr = static_cast<int>(table.records.size());
    if (nr == 0) throw InvalidInput(table.source + ": no records (a header line alone)");
    if (o.attributes.empty()) throw InvalidInput("no attributes: give COL=OBJECT,...");
    if (o.blend.base < 0 || o.blend.base >= set.num_objects()) throw InvalidInput("the base object is out of range");
    if (o.batch < 1) throw InvalidInput("glyph batch must be at least 1");
    (void)fit_camera(BoundingBox{}, o.tile);  // tile options checked before any work
    resolve_attributes();
    values_ = table_weights(table, columns_, o.weights);
    page_.records = nr;
    page_.tile = o.tile;
    page_.caption_pixels = std::clamp(o.tile.width / 9.0, 10.0, 15.0);
    page_.caption_gap = kCaptionGap;
    caption_h_ = line_height(page_.caption_pixels);
  }

  GlyphPage plan() && {
    add_titles();
    if (o_.legend) add_legend();
    add_records();
    if (const auto* grid = std::get_if<GridLayout>(&o_.layout))
      place_grid(*grid);
    else
      place_scatter(std::get<ScatterLayout>(o_.layout));
    page_.width = static_cast<int>(std::ceil(content_width_)) + 2 * kMargin;
    page_.height = static_cast<int>(std::ceil(y_)) + kMargin;
    check_page_size(page_.width, page_.height);
    page_.tile.frame = common_frame(set_, page_.tiles, o_.blend);
    return std::move(page_);
  }

 private:
  static constexpr double kTitlePixels = 22.0, kSubtitlePixels = 13.0;

  // Columns and objects, each object once, never the neutral base.
  void resolve_attributes() {
    for (const GlyphAttribute& a : o_.attributes) {
      const int i = set_.index_of(a.object);
      const std::string what = "attribute " + a.column + "=" + a.object + ": ";
      if (i == o_.blend.base)
        throw InvalidInput(
            what + "'" + a.object +
            "' is the base, the neutral shape every glyph starts from (map columns to the other objects)");
      if (std::find(objects_.begin(), objects_.end(), i) != objects_.end())
        throw InvalidInput(what + "object '" + a.object + "' has two columns");
      (void)column_index(table_, a.column, "--columns");
      columns_.push_back(a.column);
      objects_.push_back(i);
    }
  }

  // #N weights: the base 1, each attribute's object its value, the others 0.
  [[nodiscard]] std::vector<double> weights_of(const std::vector<double>& attribute_values) const {
    std::vector<double> w(set_.num_objects(), 0.0);
    w[o_.blend.base] = 1.0;
    for (size_t k = 0; k < objects_.size(); ++k) w[objects_[k]] = attribute_values[k];
    return w;
  }

  void add_text(double x, const std::string& text, double pixels, const char* role) {
    page_.texts.push_back({.x = x, .y = y_, .text = text, .pixels = pixels, .role = role});
    content_width_ = std::max(content_width_, x - kMargin + text_width(text, pixels));
    y_ += line_height(pixels);
  }

  // The title, and a line saying how the table became shapes.
  void add_titles() {
    std::string title = o_.title;
    const int nr = page_.records;
    if (title.empty())
      title = std::filesystem::path(table_.source).filename().string() + ": " + std::to_string(nr) +
              (nr == 1 ? " record" : " records");
    add_text(kMargin, title, kTitlePixels, "title");
    std::string how;
    for (size_t k = 0; k < columns_.size(); ++k)
      how += (k ? ", " : "") + columns_[k] + " \u2192 " + set_.names[objects_[k]];
    how +=
        "; " + (o_.weights.normalization == Normalization::none ? std::string("raw values")
                                                                : to_string(o_.weights.normalization) + " normalized");
    how += ", " + to_string(o_.blend.mode) + " to " + set_.names[o_.blend.base];
    add_text(kMargin, how, kSubtitlePixels, "subtitle");
    y_ += kGap;
  }

  // The base alone, then each attribute at its largest weight (1 when normalized), in one row.
  void add_legend() {
    std::vector<GlyphTile> legend;
    legend.push_back({.weights = weights_of(std::vector<double>(columns_.size(), 0.0)),
                      .caption = {set_.names[o_.blend.base], "base"},
                      .values = {}});
    for (size_t k = 0; k < columns_.size(); ++k) {
      std::vector<double> at_max(columns_.size(), 0.0);
      at_max[k] = values_.weights[0][k];
      for (const auto& record : values_.weights) at_max[k] = std::max(at_max[k], record[k]);
      legend.push_back({.weights = weights_of(at_max),
                        .caption = {columns_[k], set_.names[objects_[k]],
                                    number_text(values_.min[k]) + " \u2013 " + number_text(values_.max[k])},
                        .values = {}});
    }
    const int tw = o_.tile.width;
    int cell = tw;
    for (const GlyphTile& t : legend)
      for (const std::string& line : t.caption) cell = std::max(cell, text_width(line, page_.caption_pixels));
    cell = std::min(cell, 2 * tw) + kGap;
    for (size_t i = 0; i < legend.size(); ++i) {
      legend[i].x = kMargin + static_cast<int>(i) * cell + (cell - kGap - tw) / 2;
      legend[i].y = static_cast<int>(y_);
      for (std::string& line : legend[i].caption) line = fit_text(line, page_.caption_pixels, cell - kGap);
      page_.tiles.push_back(std::move(legend[i]));
    }
    content_width_ = std::max(content_width_, static_cast<double>(legend.size() * cell - kGap));
    y_ += o_.tile.height + kCaptionGap + 3 * caption_h_ + 2 * kGap;
  }

  // The records' tiles in table order, with their labels and hover text (placed later).
  void add_records() {
    const int label = o_.label_column.empty() ? -1 : column_index(table_, o_.label_column, "--label");
    first_record_ = page_.tiles.size();
    for (int r = 0; r < page_.records; ++r) {
      const auto& cells = table_.records[r];
      GlyphTile t{.weights = weights_of(values_.weights[r]), .record = r, .caption = {}, .values = {}};
      t.caption = {label >= 0 ? std::string(trim(cells[label])) : std::to_string(r)};
      t.values = label >= 0 ? t.caption[0] : "record " + std::to_string(r);
      for (size_t c = 0; c < table_.columns.size(); ++c)
        t.values += "\n" + table_.columns[c] + ": " + std::string(trim(cells[c]));
      page_.tiles.push_back(std::move(t));
    }
  }
  GlyphTile& tile_of(int record) { return page_.tiles[first_record_ + record]; }

  void place_grid(const GridLayout& grid) {
    const int nr = page_.records, tw = o_.tile.width, th = o_.tile.height;
    if (grid.columns < 0) throw InvalidInput("grid columns must be >= 0 (0: chosen for the page)");
    int widest = tw;  // a cell is as wide as its longest label, up to two glyphs
    for (int r = 0; r < nr; ++r) widest = std::max(widest, text_width(tile_of(r).caption[0], page_.caption_pixels));
    const int cell_w = std::min(widest, 2 * tw) + kGap, cell_h = th + kCaptionGap + caption_h_ + kGap;
    const int columns = grid.columns > 0 ? std::min(grid.columns, nr) : grid_columns(nr, cell_w, cell_h);
    std::vector<int> order(nr);
    std::iota(order.begin(), order.end(), 0);
    if (!grid.sort_column.empty()) order = sorted_records(table_, grid.sort_column);
    const auto cells = grid_cells(nr, columns, cell_w, cell_h, {kMargin, y_});
    for (int i = 0; i < nr; ++i) {
      GlyphTile& t = tile_of(order[i]);
      t.x = static_cast<int>(cells[i].x()) + (cell_w - kGap - tw) / 2;
      t.y = static_cast<int>(cells[i].y());
      t.caption[0] = fit_text(t.caption[0], page_.caption_pixels, cell_w - kGap);
    }
    content_width_ = std::max(content_width_, static_cast<double>(columns * cell_w - kGap));
    y_ += ((nr + columns - 1) / columns) * cell_h;
  }

  void place_scatter(const ScatterLayout& xy) {
    const int nr = page_.records, tw = o_.tile.width, th = o_.tile.height;
    const std::vector<double> xs = raw_column(table_, xy.x_column), ys = raw_column(table_, xy.y_column);
    page_.footprint = {.half_width = 0.5 * (tw + kGap),
                       .above = 0.5 * (th + kGap),
                       .below = 0.5 * th + kCaptionGap + caption_h_ + 0.5 * kGap};
    const Footprint& f = page_.footprint;
    if (xy.width < 0 || xy.height < 0) throw InvalidInput("the plot area's size must be positive");
    // By default room for about twice the glyphs' cells, so that clusters can spread.
    const double side = std::ceil(std::sqrt(2.0 * nr)) * std::max(2 * f.half_width, f.above + f.below);
    PageRect area{.x = kMargin,
                  .y = y_,
                  .width = std::max(xy.width > 0 ? xy.width : side, 2 * f.half_width),
                  .height = std::max(xy.height > 0 ? xy.height : side, f.above + f.below)};
    check_page_size(area.width + 2 * kMargin, area.bottom());  // before the layout's work
    std::vector<Eigen::Vector2d> points = scatter_points(xs, ys, area, f);
    page_.overlaps = separate_footprints(points, f, area);
    for (int r = 0; r < nr; ++r) {
      GlyphTile& t = tile_of(r);
      t.x = static_cast<int>(std::lround(points[r].x() - 0.5 * tw));
      t.y = static_cast<int>(std::lround(points[r].y() - 0.5 * th));
      t.caption[0] = fit_text(t.caption[0], page_.caption_pixels, tw + kGap);
    }
    page_.plot_area = area;
    page_.outlines.push_back(area);
    content_width_ = std::max(content_width_, area.width);
    const auto [xlo, xhi] = std::minmax_element(xs.begin(), xs.end());
    const auto [ylo, yhi] = std::minmax_element(ys.begin(), ys.end());
    y_ = area.bottom() + kCaptionGap;
    add_text(kMargin,
             "x: " + xy.x_column + " (" + number_text(*xlo) + " \u2013 " + number_text(*xhi) +
                 ")    y: " + xy.y_column + " (" + number_text(*ylo) + " \u2013 " + number_text(*yhi) + ", up)",
             kSubtitlePixels, "axis");
  }

  const CompatibleSet& set_;
  const DataTable& table_;
  const GlyphOptions& o_;
  std::vector<std::string> columns_;
  std::vector<int> objects_;
  TableWeights values_;
  GlyphPage page_;
  int caption_h_ = 0;
  size_t first_record_ = 0;
  double y_ = kMargin;
  double content_width_ = 0.0;
};

}  // namespace

GlyphPage plan_glyph_page(const CompatibleSet& set, const DataTable& table, const GlyphOptions& options) {
  return PagePlanner(set, table, options).plan();
}

GlyphPicture draw_glyphs(const CompatibleSet& set, const DataTable& table, const GlyphOptions& o, GlyphFormat format,
                         const ProgressCallback& progress) {
  GlyphPicture picture{.page = plan_glyph_page(set, table, o), .bytes = {}};
  picture.bytes = encode_glyph_page(set, picture.page, o, format, progress);
  return picture;
}

}  // namespace mm
