// Glyph pages rendered and written: the pictures in parallel batches, the page as PNG, SVG or HTML
// (glyphs.h).
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "multimorph/blend/blend.h"
#include "multimorph/core/errors.h"
#include "multimorph/render/glyphs.h"
#include "multimorph/render/text.h"

namespace mm {

GlyphFormat glyph_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return GlyphFormat::png;
  if (ext == ".svg") return GlyphFormat::svg;
  if (ext == ".html" || ext == ".htm") return GlyphFormat::html;
  throw InvalidInput(path.string() + ": unknown picture format '" + ext + "' (.png, .svg or .html)");
}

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
  int y = t.y + page.tile.height + page.caption_gap;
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
        double top = t.y + th + page.caption_gap;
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

}  // namespace mm
