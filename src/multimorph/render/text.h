#pragma once
//! Text in images (contact-sheet labels): DejaVu Sans from Debian's fonts-dejavu-core
//! (kFontPath), rasterized with stb_truetype, anti-aliased, in mixed case and any Unicode the font
//! has (UTF-8 in). Where that file is missing, a built-in 5×7 bitmap font (digits, upper-case
//! letters, common punctuation; a hollow box for anything else) stands in, scaled to the size.
#include <string_view>

#include "multimorph/render/image.h"

namespace mm {

inline constexpr const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

//! Whether kFontPath was loaded (else the bitmap font draws).
[[nodiscard]] bool have_font();

//! The height of a line of text at `pixels` (the font's ascent to descent, plus its line gap).
[[nodiscard]] int line_height(double pixels);

//! Where a line's baseline lies below its top (as draw_text puts it), and the font's em size at
//! `pixels`: what an SVG `<text>` needs to set the same line (font-size = em, y = top + ascent).
struct FontMetrics {
  double ascent = 0.0;
  double em = 0.0;
};
[[nodiscard]] FontMetrics font_metrics(double pixels);

//! The width in pixels of one line of `text` (UTF-8) at `pixels`.
[[nodiscard]] int text_width(std::string_view text, double pixels);

//! Draws one line of `text` (UTF-8) with the top of its line at y and its left at x, clipped to the
//! image; `pixels` is the font size (ascent to descent). Deterministic: the same text, size and font
//! file give the same pixels.
void draw_text(Image& image, int x, int y, std::string_view text, Color color, double pixels);

}  // namespace mm
