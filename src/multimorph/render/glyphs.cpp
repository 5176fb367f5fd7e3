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

GlyphFormat glyph_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return GlyphFormat::png;
  if (ext == ".svg") return GlyphFormat::svg;
  if (ext == ".html" || ext == ".htm") return GlyphFormat::html;
  throw InvalidInput(path.string() + ": unknown picture format '" + ext + "' (.png, .svg or .html)");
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

void extend(BoundingBox& box, bool& empty, const std::vector<Vec3>& positions) {
  for (const Vec3& p : positions) {
    if (!p.allFinite()) continue;
    if (empty) box = {p, p}, empty = false;
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
}

// The box around every tile's blend: one frame, so that every glyph is seen by the same camera.
BoundingBox common_frame(const CompatibleSet& set, const std::vector<GlyphTile>& tiles, const BlendOptions& blend) {
  const PreparedBlend blender(set, blend);
  std::vector<BoundingBox> boxes(tiles.size());
  std::vector<char> found(tiles.size(), 0);
  tbb::parallel_for(size_t{0}, tiles.size(), [&](size_t i) {
    bool empty = true;
    extend(boxes[i], empty, blender.positions(tiles[i].weights));
    found[i] = !empty;
  });
  BoundingBox box;
  bool empty = true;
  for (size_t i = 0; i < tiles.size(); ++i)  // min and max are exact: the order does not matter
    if (found[i]) extend(box, empty, {boxes[i].min, boxes[i].max});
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

}  // namespace

GlyphPage plan_glyph_page(const CompatibleSet& set, const DataTable& table, const GlyphOptions& o) {
  const int n = set.num_objects();
  const int nr = static_cast<int>(table.records.size());
  if (nr == 0) throw InvalidInput(table.source + ": no records (a header line alone)");
  if (o.attributes.empty()) throw InvalidInput("no attributes: give COL=OBJECT,...");
  if (o.blend.base < 0 || o.blend.base >= n) throw InvalidInput("the base object is out of range");
  if (o.batch < 1) throw InvalidInput("glyph batch must be at least 1");
  (void)fit_camera(BoundingBox{}, o.tile);  // tile options checked before any work

  // Attributes: columns and objects, each object once, never the neutral base.
  std::vector<std::string> columns;
  std::vector<int> objects;
  for (const GlyphAttribute& a : o.attributes) {
    const int i = set.index_of(a.object);
    if (i == o.blend.base)
      throw InvalidInput("attribute " + a.column + "=" + a.object + ": '" + a.object +
                         "' is the base, the neutral shape every glyph starts from (map columns to the other objects)");
    if (std::find(objects.begin(), objects.end(), i) != objects.end())
      throw InvalidInput("attribute " + a.column + "=" + a.object + ": object '" + a.object + "' has two columns");
    (void)column_index(table, a.column, "--columns");
    columns.push_back(a.column);
    objects.push_back(i);
  }
  const TableWeights values = table_weights(table, columns, o.weights);
  auto weights_of = [&](const std::vector<double>& attribute_values) {
    std::vector<double> w(n, 0.0);
    w[o.blend.base] = 1.0;
    for (size_t k = 0; k < objects.size(); ++k) w[objects[k]] = attribute_values[k];
    return w;
  };

  GlyphPage page;
  page.records = nr;
  page.tile = o.tile;
  const double caption_px = std::clamp(o.tile.width / 9.0, 10.0, 15.0);
  page.caption_pixels = caption_px;
  const int caption_h = line_height(caption_px);
  const double title_px = 22.0, subtitle_px = 13.0;
  const int tw = o.tile.width, th = o.tile.height;

  // Title and a line saying how the table became shapes.
  double y = kMargin;
  std::string title = o.title;
  if (title.empty())
    title = std::filesystem::path(table.source).filename().string() + ": " + std::to_string(nr) +
            (nr == 1 ? " record" : " records");
  page.texts.push_back({.x = kMargin, .y = y, .text = title, .pixels = title_px, .role = "title"});
  y += line_height(title_px);
  std::string how;
  for (size_t k = 0; k < columns.size(); ++k) how += (k ? ", " : "") + columns[k] + " \u2192 " + set.names[objects[k]];
  how += "; " + to_string(o.weights.normalization) + " normalized, " + to_string(o.blend.mode) + " to " +
         set.names[o.blend.base];
  if (o.weights.normalization == Normalization::none) how.replace(how.find("none normalized"), 15, "raw values");
  page.texts.push_back({.x = kMargin, .y = y, .text = how, .pixels = subtitle_px, .role = "subtitle"});
  y += line_height(subtitle_px) + kGap;
  double content_width = std::max(text_width(title, title_px), text_width(how, subtitle_px));

  // Legend: the base alone, then each attribute at its largest weight (1 when normalized).
  if (o.legend) {
    std::vector<GlyphTile> legend;
    legend.push_back({.weights = weights_of(std::vector<double>(columns.size(), 0.0)),
                      .caption = {set.names[o.blend.base], "base"},
                      .values = {}});
    for (size_t k = 0; k < columns.size(); ++k) {
      std::vector<double> at_max(columns.size(), 0.0);
      at_max[k] = values.weights[0][k];
      for (const auto& record : values.weights) at_max[k] = std::max(at_max[k], record[k]);
      legend.push_back({.weights = weights_of(at_max),
                        .caption = {columns[k], set.names[objects[k]],
                                    number_text(values.min[k]) + " \u2013 " + number_text(values.max[k])},
                        .values = {}});
    }
    int cell = tw;
    for (const GlyphTile& t : legend)
      for (const std::string& line : t.caption) cell = std::max(cell, text_width(line, caption_px));
    cell = std::min(cell, 2 * tw) + kGap;
    for (size_t i = 0; i < legend.size(); ++i) {
      legend[i].x = kMargin + static_cast<int>(i) * cell + (cell - kGap - tw) / 2;
      legend[i].y = static_cast<int>(y);
      for (std::string& line : legend[i].caption) line = fit_text(line, caption_px, cell - kGap);
      page.tiles.push_back(std::move(legend[i]));
    }
    content_width = std::max(content_width, static_cast<double>(legend.size() * cell - kGap));
    y += th + kCaptionGap + 3 * caption_h + 2 * kGap;
  }

  // The records' tiles, in table order; labels and hover text.
  const int label_column = o.label_column.empty() ? -1 : column_index(table, o.label_column, "--label");
  const size_t first_record = page.tiles.size();
  for (int r = 0; r < nr; ++r) {
    GlyphTile t{.weights = weights_of(values.weights[r]), .record = r, .caption = {}, .values = {}};
    t.caption = {label_column >= 0 ? std::string(trim(table.records[r][label_column])) : std::to_string(r)};
    t.values = label_column >= 0 ? t.caption[0] + "\n" : "record " + std::to_string(r) + "\n";
    for (size_t c = 0; c < table.columns.size(); ++c)
      t.values +=
          table.columns[c] + ": " + std::string(trim(table.records[r][c])) + (c + 1 < table.columns.size() ? "\n" : "");
    page.tiles.push_back(std::move(t));
  }
  auto tile_of = [&](int record) -> GlyphTile& { return page.tiles[first_record + record]; };

  double area_bottom = y;
  if (const auto* grid = std::get_if<GridLayout>(&o.layout)) {
    int widest = tw;
    for (int r = 0; r < nr; ++r) widest = std::max(widest, text_width(tile_of(r).caption[0], caption_px));
    const int cell_w = std::min(widest, 2 * tw) + kGap, cell_h = th + kCaptionGap + caption_h + kGap;
    if (grid->columns < 0) throw InvalidInput("grid columns must be >= 0 (0: chosen for the page)");
    const int cols = grid->columns > 0 ? std::min(grid->columns, nr) : grid_columns(nr, cell_w, cell_h);
    std::vector<int> order(nr);
    std::iota(order.begin(), order.end(), 0);
    if (!grid->sort_column.empty()) order = sorted_records(table, grid->sort_column);
    const auto cells = grid_cells(nr, cols, cell_w, cell_h, {kMargin, y});
    for (int i = 0; i < nr; ++i) {
      GlyphTile& t = tile_of(order[i]);
      t.x = static_cast<int>(cells[i].x()) + (cell_w - kGap - tw) / 2;
      t.y = static_cast<int>(cells[i].y());
      t.caption[0] = fit_text(t.caption[0], caption_px, cell_w - kGap);
    }
    content_width = std::max(content_width, static_cast<double>(cols * cell_w - kGap));
    area_bottom = y + ((nr + cols - 1) / cols) * cell_h;
  } else {
    const auto& xy = std::get<ScatterLayout>(o.layout);
    const std::vector<double> xs = raw_column(table, xy.x_column), ys = raw_column(table, xy.y_column);
    page.footprint = {.half_width = 0.5 * (tw + kGap),
                      .above = 0.5 * (th + kGap),
                      .below = 0.5 * th + kCaptionGap + caption_h + 0.5 * kGap};
    const Footprint& f = page.footprint;
    const double cell = std::max(2 * f.half_width, f.above + f.below);
    const double side = std::ceil(std::sqrt(2.0 * nr)) * cell;
    if (xy.width < 0 || xy.height < 0) throw InvalidInput("the plot area's size must be positive");
    PageRect area{
        .x = kMargin, .y = y, .width = xy.width > 0 ? xy.width : side, .height = xy.height > 0 ? xy.height : side};
    area.width = std::max(area.width, 2 * f.half_width);
    area.height = std::max(area.height, f.above + f.below);
    check_page_size(area.width + 2 * kMargin, area.height + y);
    std::vector<Eigen::Vector2d> points = scatter_points(xs, ys, area, f);
    page.overlaps = separate_footprints(points, f, area);
    for (int r = 0; r < nr; ++r) {
      GlyphTile& t = tile_of(r);
      t.x = static_cast<int>(std::lround(points[r].x() - 0.5 * tw));
      t.y = static_cast<int>(std::lround(points[r].y() - 0.5 * th));
      t.caption[0] = fit_text(t.caption[0], caption_px, tw + kGap);
    }
    page.plot_area = area;
    page.outlines.push_back(area);
    const auto [xlo, xhi] = std::minmax_element(xs.begin(), xs.end());
    const auto [ylo, yhi] = std::minmax_element(ys.begin(), ys.end());
    const std::string axes = "x: " + xy.x_column + " (" + number_text(*xlo) + " \u2013 " + number_text(*xhi) +
                             ")    y: " + xy.y_column + " (" + number_text(*ylo) + " \u2013 " + number_text(*yhi) +
                             ", up)";
    page.texts.push_back(
        {.x = kMargin, .y = area.bottom() + kCaptionGap, .text = axes, .pixels = subtitle_px, .role = "axis"});
    content_width = std::max({content_width, area.width, static_cast<double>(text_width(axes, subtitle_px))});
    area_bottom = area.bottom() + kCaptionGap + line_height(subtitle_px);
  }
  page.width = static_cast<int>(std::ceil(content_width)) + 2 * kMargin;
  page.height = static_cast<int>(std::ceil(area_bottom)) + kMargin;
  check_page_size(page.width, page.height);

  page.tile.frame = common_frame(set, page.tiles, o.blend);
  return page;
}

// ---------------------------------------------------------------------------------------------
// Rendering and writing

void render_glyph_tiles(const CompatibleSet& set, const GlyphPage& page, const GlyphOptions& o,
                        const std::function<void(size_t, const Image&)>& sink, const ProgressCallback& progress) {
  const PreparedBlend blender(set, o.blend);
  const size_t n = page.tiles.size(), batch = static_cast<size_t>(std::max(1, o.batch));
  std::vector<Image> pictures(std::min(n, batch));
  for (size_t first = 0; first < n; first += batch) {
    const size_t last = std::min(n, first + batch);
    // Each tile exactly as `render` draws that blend; rows inside a tile are parallel too.
    tbb::parallel_for(first, last, [&](size_t i) {
      pictures[i - first] =
          MeshRenderer(blender.mesh(page.tiles[i].weights), nullptr, page.tile.crease_angle_deg).render(page.tile);
    });
    for (size_t i = first; i < last; ++i) sink(i, pictures[i - first]);
    report_progress(progress, "rendering glyphs", static_cast<double>(last) / n);
  }
}

namespace {

constexpr Color kOutline{180, 180, 180};

// Copies the picture's pixels that are not background, so that where crowded glyphs overlap the
// later one does not cover the earlier one with its empty corners.
void paste(Image& page, const Image& picture, int x0, int y0, Color background) {
  for (int y = 0; y < picture.height; ++y)
    for (int x = 0; x < picture.width; ++x) {
      const int px = x0 + x, py = y0 + y;
      if (px < 0 || py < 0 || px >= page.width || py >= page.height) continue;
      const Color c = picture.at(x, y);
      if (!(c == background)) page.set(px, py, c);
    }
}

void outline(Image& image, const PageRect& r, Color c) {
  const int x = static_cast<int>(r.x), y = static_cast<int>(r.y), w = static_cast<int>(r.width),
            h = static_cast<int>(r.height);
  fill_rect(image, x, y, w, 1, c);
  fill_rect(image, x, y + h - 1, w, 1, c);
  fill_rect(image, x, y, 1, h, c);
  fill_rect(image, x + w - 1, y, 1, h, c);
}

void draw_captions(Image& image, const GlyphPage& page, const GlyphTile& t, Color color) {
  int y = t.y + page.tile.height + kCaptionGap;
  for (const std::string& line : t.caption) {
    const int w = text_width(line, page.caption_pixels);
    draw_text(image, t.x + (page.tile.width - w) / 2, y, line, color, page.caption_pixels);
    y += line_height(page.caption_pixels);
  }
}

std::string base64(std::string_view bytes) {
  static constexpr char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t k = std::min<size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (size_t j = 0; j < 3; ++j) v = (v << 8) | (j < k ? static_cast<unsigned char>(bytes[i + j]) : 0u);
    for (size_t j = 0; j < 4; ++j) out += j <= k ? kDigits[(v >> (18 - 6 * j)) & 63] : '=';
  }
  return out;
}

std::string xml_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A coordinate as SVG text: at most two decimals, no trailing zeros (locale-independent).
std::string num(double v) {
  char s[32];
  const auto [end, ec] = std::to_chars(s, s + sizeof s, std::round(v * 100.0) / 100.0);
  return std::string(s, ec == std::errc() ? end : s);
}

std::string hex(Color c) {
  char s[8];
  std::snprintf(s, sizeof s, "#%02x%02x%02x", c.r, c.g, c.b);
  return s;
}

// One line of SVG text at the place draw_text puts it (its top at y).
std::string svg_text(double x, double top, std::string_view text, double pixels, std::string_view role, bool centred) {
  const FontMetrics m = font_metrics(pixels);
  return "<text class=\"" + std::string(role) + "\" x=\"" + num(x) + "\" y=\"" + num(top + m.ascent) +
         "\" font-size=\"" + num(m.em) + "\"" + (centred ? " text-anchor=\"middle\"" : "") + ">" + xml_escape(text) +
         "</text>\n";
}

std::string encode_svg(const CompatibleSet& set, const GlyphPage& page, const GlyphOptions& o, bool html,
                       const ProgressCallback& progress) {
  std::string out;
  const std::string w = std::to_string(page.width), h = std::to_string(page.height);
  out += "<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" width=\"" + w +
         "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " + h + "\">\n";
  out += "<rect width=\"" + w + "\" height=\"" + h + "\" fill=\"" + hex(page.tile.background) + "\"/>\n";
  out += "<g font-family=\"DejaVu Sans, Verdana, sans-serif\" fill=\"" + hex(o.text_color) + "\">\n";
  for (const PageRect& r : page.outlines)
    out += "<rect x=\"" + num(r.x + 0.5) + "\" y=\"" + num(r.y + 0.5) + "\" width=\"" + num(r.width - 1) +
           "\" height=\"" + num(r.height - 1) + "\" fill=\"none\" stroke=\"" + hex(kOutline) + "\"/>\n";
  for (const PageText& t : page.texts) out += svg_text(t.x, t.y, t.text, t.pixels, t.role, false);
  const double tw = page.tile.width, th = page.tile.height;
  render_glyph_tiles(
      set, page, o,
      [&](size_t i, const Image& picture) {
        const GlyphTile& t = page.tiles[i];
        const bool legend = t.record < 0;
        out += legend ? "<g class=\"legend\">\n"
                      : "<g class=\"glyph\" data-record=\"" + std::to_string(t.record) + "\">\n";
        if (!legend) out += "<title>" + xml_escape(t.values) + "</title>\n";
        if (html && !legend)
          out += "<rect class=\"hit\" x=\"" + num(t.x) + "\" y=\"" + num(t.y) + "\" width=\"" + num(tw) +
                 "\" height=\"" + num(th) + "\" fill=\"none\"/>\n";
        out += "<image x=\"" + num(t.x) + "\" y=\"" + num(t.y) + "\" width=\"" + num(tw) + "\" height=\"" + num(th) +
               "\" xlink:href=\"data:image/png;base64," + base64(encode_png(picture)) + "\"/>\n";
        double top = t.y + th + kCaptionGap;
        for (const std::string& line : t.caption) {
          out += svg_text(t.x + 0.5 * tw, top, line, page.caption_pixels, legend ? "legend" : "label", true);
          top += line_height(page.caption_pixels);
        }
        out += "</g>\n";
      },
      progress);
  out += "</g>\n</svg>\n";
  if (!html) return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n" + out;
  const std::string& title = page.texts.empty() ? std::string("glyphs") : page.texts[0].text;
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + xml_escape(title) +
         "</title>\n<style>\nbody { margin: 0; font-family: 'DejaVu Sans', Verdana, sans-serif; }\n"
         ".glyph .hit { pointer-events: all; }\n.glyph:hover .hit { stroke: #3070d0; stroke-width: 2; }\n"
         "#values { position: fixed; right: 8px; top: 8px; margin: 0; padding: 6px 10px; background: #fffffff0; "
         "border: 1px solid #888; font-size: 13px; white-space: pre; display: none; }\n</style>\n</head>\n<body>\n" +
         out +
         "<pre id=\"values\"></pre>\n<script>\n"
         "// A record's values beside the page while the pointer is on its glyph.\n"
         "const values = document.getElementById('values');\n"
         "for (const g of document.querySelectorAll('g.glyph')) {\n"
         "  g.addEventListener('mouseenter', () => {\n"
         "    values.textContent = g.querySelector('title').textContent;\n"
         "    values.style.display = 'block';\n  });\n"
         "  g.addEventListener('mouseleave', () => { values.style.display = 'none'; });\n}\n"
         "</script>\n</body>\n</html>\n";
}

}  // namespace

Image draw_glyph_page(const CompatibleSet& set, const GlyphPage& page, const GlyphOptions& o,
                      const ProgressCallback& progress) {
  Image image(page.width, page.height, page.tile.background);
  for (const PageRect& r : page.outlines) outline(image, r, kOutline);
  render_glyph_tiles(
      set, page, o,
      [&](size_t i, const Image& picture) {
        paste(image, picture, page.tiles[i].x, page.tiles[i].y, page.tile.background);
      },
      progress);
  for (const GlyphTile& t : page.tiles) draw_captions(image, page, t, o.text_color);  // over any overlap
  for (const PageText& t : page.texts)
    draw_text(image, static_cast<int>(t.x), static_cast<int>(t.y), t.text, o.text_color, t.pixels);
  return image;
}

std::string encode_glyph_page(const CompatibleSet& set, const GlyphPage& page, const GlyphOptions& o,
                              GlyphFormat format, const ProgressCallback& progress) {
  if (format == GlyphFormat::png) return encode_png(draw_glyph_page(set, page, o, progress));
  return encode_svg(set, page, o, format == GlyphFormat::html, progress);
}

GlyphPicture draw_glyphs(const CompatibleSet& set, const DataTable& table, const GlyphOptions& o, GlyphFormat format,
                         const ProgressCallback& progress) {
  GlyphPicture picture{.page = plan_glyph_page(set, table, o), .bytes = {}};
  picture.bytes = encode_glyph_page(set, picture.page, o, format, progress);
  return picture;
}

}  // namespace mm
