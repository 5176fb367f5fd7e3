// Text in images: TrueType through stb_truetype, or the built-in bitmap font (text.h).
#include "multimorph/render/text.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

#define STBTT_STATIC
#define STB_TRUETYPE_IMPLEMENTATION
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#endif
#include <stb_truetype.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace mm {
namespace {

// The font file and stb_truetype's view of it, loaded once (thread-safe static initialization).
struct Font {
  std::vector<unsigned char> data;
  stbtt_fontinfo info{};
  bool ok = false;
  int ascent = 0, descent = 0, gap = 0;

  Font() {
    std::ifstream in(kFontPath, std::ios::binary);
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    ok = !data.empty() && stbtt_InitFont(&info, data.data(), stbtt_GetFontOffsetForIndex(data.data(), 0)) != 0;
    if (ok) stbtt_GetFontVMetrics(&info, &ascent, &descent, &gap);
  }
  [[nodiscard]] float scale(double pixels) const {
    return stbtt_ScaleForPixelHeight(&info, static_cast<float>(pixels));
  }
};

const Font& font() {
  static const Font f;
  return f;
}

// UTF-8 to code points; a malformed byte becomes U+FFFD.
std::vector<int> code_points(std::string_view s) {
  std::vector<int> out;
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const int length = b < 0x80 ? 1 : (b >> 5) == 6 ? 2 : (b >> 4) == 14 ? 3 : (b >> 3) == 30 ? 4 : 0;
    if (length == 0 || i + length > s.size()) {
      out.push_back(0xFFFD), ++i;
      continue;
    }
    int c = length == 1 ? b : b & (0x7F >> length);
    bool good = true;
    for (int k = 1; k < length; ++k) {
      const auto t = static_cast<unsigned char>(s[i + k]);
      good = good && (t >> 6) == 2;
      c = (c << 6) | (t & 0x3F);
    }
    out.push_back(good ? c : 0xFFFD);
    i += good ? length : 1;
  }
  return out;
}

// The bitmap font: 5×7 dots in a 6-dot advance.
struct Glyph {
  int c;
  const char* rows[7];
};

constexpr Glyph kFont[] = {
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'A', {".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'B', {"####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."}},
    {'C', {".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."}},
    {'D', {"###..", "#..#.", "#...#", "#...#", "#...#", "#..#.", "###.."}},
    {'E', {"#####", "#....", "#....", "####.", "#....", "#....", "#####"}},
    {'F', {"#####", "#....", "#....", "####.", "#....", "#....", "#...."}},
    {'G', {".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"}},
    {'H', {"#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"}},
    {'I', {".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'J', {"..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'K', {"#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"}},
    {'L', {"#....", "#....", "#....", "#....", "#....", "#....", "#####"}},
    {'M', {"#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"}},
    {'N', {"#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"}},
    {'O', {".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'P', {"####.", "#...#", "#...#", "####.", "#....", "#....", "#...."}},
    {'Q', {".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"}},
    {'R', {"####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"}},
    {'S', {".####", "#....", "#....", ".###.", "....#", "....#", "####."}},
    {'T', {"#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."}},
    {'U', {"#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."}},
    {'V', {"#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'W', {"#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."}},
    {'X', {"#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"}},
    {'Y', {"#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."}},
    {'Z', {"#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"}},
    {' ', {".....", ".....", ".....", ".....", ".....", ".....", "....."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {';', {".....", ".##..", ".##..", ".....", ".##..", "..#..", ".#..."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'_', {".....", ".....", ".....", ".....", ".....", ".....", "#####"}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'#', {".#.#.", ".#.#.", "#####", ".#.#.", "#####", ".#.#.", ".#.#."}},
    {'\'', {"..#..", "..#..", ".#...", ".....", ".....", ".....", "....."}},
    {'!', {"..#..", "..#..", "..#..", "..#..", "..#..", ".....", "..#.."}},
    {'?', {".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."}},
    {'<', {"...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."}},
    {'>', {".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."}},
    {'*', {".....", "..#..", "#.#.#", ".###.", "#.#.#", "..#..", "....."}},
};
constexpr Glyph kUnknown = {'?', {"#####", "#...#", "#...#", "#...#", "#...#", "#...#", "#####"}};

const Glyph& glyph(int c) {
  const int u = c < 128 ? std::toupper(c) : -1;
  for (const Glyph& g : kFont)
    if (g.c == u) return g;
  return kUnknown;
}
int dot_size(double pixels) { return std::max(1, static_cast<int>(std::lround(pixels / 9.0))); }

void blend(Image& image, int x, int y, Color c, int alpha) {
  if (x < 0 || y < 0 || x >= image.width || y >= image.height || alpha <= 0) return;
  const Color p = image.at(x, y);
  const auto mix = [alpha](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>((a * (255 - alpha) + b * alpha + 127) / 255);
  };
  image.set(x, y, {mix(p.r, c.r), mix(p.g, c.g), mix(p.b, c.b)});
}

}  // namespace

bool have_font() { return font().ok; }

int line_height(double pixels) {
  const Font& f = font();
  if (!f.ok) return 9 * dot_size(pixels);
  return static_cast<int>(std::ceil((f.ascent - f.descent + f.gap) * f.scale(pixels)));
}

FontMetrics font_metrics(double pixels) {
  const Font& f = font();
  if (!f.ok) return {static_cast<double>(8 * dot_size(pixels)), 9.0 * dot_size(pixels)};
  const float scale = f.scale(pixels);
  return {static_cast<double>(std::lround(f.ascent * scale)),
          static_cast<double>(scale / stbtt_ScaleForMappingEmToPixels(&f.info, 1.0f))};
}

int text_width(std::string_view text, double pixels) {
  const std::vector<int> cps = code_points(text);
  const Font& f = font();
  if (!f.ok) return cps.empty() ? 0 : static_cast<int>(cps.size()) * 6 * dot_size(pixels) - dot_size(pixels);
  const float scale = f.scale(pixels);
  float x = 0;
  for (size_t i = 0; i < cps.size(); ++i) {
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&f.info, cps[i], &advance, &bearing);
    x += advance * scale;
    if (i + 1 < cps.size()) x += scale * stbtt_GetCodepointKernAdvance(&f.info, cps[i], cps[i + 1]);
  }
  return static_cast<int>(std::ceil(x));
}

void draw_text(Image& image, int x, int y, std::string_view text, Color color, double pixels) {
  const std::vector<int> cps = code_points(text);
  const Font& f = font();
  if (!f.ok) {
    const int dot = dot_size(pixels);
    for (size_t i = 0; i < cps.size(); ++i) {
      const Glyph& g = glyph(cps[i]);
      const int gx = x + static_cast<int>(i) * 6 * dot;
      for (int row = 0; row < 7; ++row)
        for (int col = 0; col < 5; ++col)
          if (g.rows[row][col] == '#') fill_rect(image, gx + col * dot, y + dot + row * dot, dot, dot, color);
    }
    return;
  }
  const float scale = f.scale(pixels);
  const int baseline = y + static_cast<int>(std::lround(f.ascent * scale));
  float pen = static_cast<float>(x);
  std::vector<unsigned char> bitmap;
  for (size_t i = 0; i < cps.size(); ++i) {
    if (pen >= image.width) break;
    // The glyph at its sub-pixel pen position, so that spacing does not drift with rounding.
    const float shift = pen - std::floor(pen);
    int x0, y0, x1, y1;
    stbtt_GetCodepointBitmapBoxSubpixel(&f.info, cps[i], scale, scale, shift, 0, &x0, &y0, &x1, &y1);
    const int w = x1 - x0, h = y1 - y0;
    if (w > 0 && h > 0) {
      bitmap.assign(static_cast<size_t>(w) * h, 0);
      stbtt_MakeCodepointBitmapSubpixel(&f.info, bitmap.data(), w, h, w, scale, scale, shift, 0, cps[i]);
      const int left = static_cast<int>(std::floor(pen)) + x0, top = baseline + y0;
      for (int r = 0; r < h; ++r)
        for (int c = 0; c < w; ++c) blend(image, left + c, top + r, color, bitmap[static_cast<size_t>(r) * w + c]);
    }
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&f.info, cps[i], &advance, &bearing);
    pen += advance * scale;
    if (i + 1 < cps.size()) pen += scale * stbtt_GetCodepointKernAdvance(&f.info, cps[i], cps[i + 1]);
  }
}

}  // namespace mm
