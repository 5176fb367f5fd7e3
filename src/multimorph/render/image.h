#pragma once
//! 8-bit RGB images for headless pictures: PNG encoding (libpng, deterministic bytes), simple
//! drawing and a built-in 5×7 bitmap font for labels on contact-sheet tiles.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace mm {

//! An sRGB colour, 8 bits per channel.
struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Color&, const Color&) = default;
};

//! "R,G,B" (integers 0–255) or "#rrggbb" (hex, either case). \throw InvalidInput otherwise.
[[nodiscard]] Color parse_color(std::string_view text);

//! A width × height RGB image, rows top to bottom, 3 bytes per pixel.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  //!< 3 × width × height bytes, r g b per pixel, row-major

  Image() = default;
  //! \throw InvalidInput for a non-positive size or one above 32768 per side.
  Image(int width, int height, Color fill = {});

  [[nodiscard]] Color at(int x, int y) const {
    const std::uint8_t* p = &pixels[3 * (static_cast<std::size_t>(y) * width + x)];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Color c) {
    std::uint8_t* p = &pixels[3 * (static_cast<std::size_t>(y) * width + x)];
    p[0] = c.r, p[1] = c.g, p[2] = c.b;
  }
  //! Number of pixels that differ from `c`.
  [[nodiscard]] long count_not(Color c) const;
};

//! The image as PNG bytes (8-bit RGB, no timestamps or other varying chunks: same image, same bytes).
//! \throw IoError when libpng fails.
[[nodiscard]] std::string encode_png(const Image& image);

//! Writes the image as PNG atomically. \throw IoError "<path>: <why>".
void write_png(const std::filesystem::path& path, const Image& image);

//! The image as baseline JPEG bytes, quality 1–100 (stb_image_write). \throw InvalidInput for an
//! empty image or a quality out of range.
[[nodiscard]] std::string encode_jpeg(const Image& image, int quality = 92);

enum class ImageFormat { png, jpeg };
//! By the path's extension: .png, or .jpg / .jpeg (any case).
//! \throw InvalidInput "<path>: ..." for another extension (nothing is written in a format the
//! name does not say).
[[nodiscard]] ImageFormat image_format_of(const std::filesystem::path& path);
//! The image's bytes in `format`.
[[nodiscard]] std::string encode_image(const Image& image, ImageFormat format);
//! Writes the image atomically in the format its extension names (image_format_of).
void write_image(const std::filesystem::path& path, const Image& image);

//! Fills the rectangle [x, x + w) × [y, y + h), clipped to the image.
void fill_rect(Image& image, int x, int y, int w, int h, Color c);

//! Copies `src` with its top-left corner at (x, y), clipped to `dst`.
void blit(Image& dst, const Image& src, int x, int y);

}  // namespace mm
