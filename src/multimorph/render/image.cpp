#include "multimorph/render/image.h"

#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <csetjmp>
#include <cstring>

#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"

// stb's JPEG writer, compiled here with internal linkage (no symbol clashes with other copies).
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wunused-function"
#include <stb_image_write.h>
#pragma GCC diagnostic pop

namespace mm {

Color parse_color(std::string_view text) {
  const std::string bad = "colour '" + std::string(text) + "': expected R,G,B (0-255) or #rrggbb";
  if (!text.empty() && text[0] == '#') {
    if (text.size() != 7) throw InvalidInput(bad);
    std::array<std::uint8_t, 3> v{};
    for (int i = 0; i < 3; ++i) {
      const char* first = text.data() + 1 + 2 * i;
      unsigned x = 0;
      const auto [end, ec] = std::from_chars(first, first + 2, x, 16);
      if (ec != std::errc() || end != first + 2) throw InvalidInput(bad);
      v[i] = static_cast<std::uint8_t>(x);
    }
    return {v[0], v[1], v[2]};
  }
  std::array<std::uint8_t, 3> v{};
  size_t pos = 0;
  for (int i = 0; i < 3; ++i) {
    while (pos < text.size() && text[pos] == ' ') ++pos;
    int x = -1;
    const auto [end, ec] = std::from_chars(text.data() + pos, text.data() + text.size(), x);
    if (ec != std::errc() || x < 0 || x > 255) throw InvalidInput(bad);
    pos = static_cast<size_t>(end - text.data());
    while (pos < text.size() && text[pos] == ' ') ++pos;
    if (i < 2) {
      if (pos >= text.size() || text[pos] != ',') throw InvalidInput(bad);
      ++pos;
    }
    v[i] = static_cast<std::uint8_t>(x);
  }
  if (pos != text.size()) throw InvalidInput(bad);
  return {v[0], v[1], v[2]};
}

Image::Image(int w, int h, Color fill) : width(w), height(h) {
  if (w <= 0 || h <= 0 || w > 32768 || h > 32768)
    throw InvalidInput("image size " + std::to_string(w) + "x" + std::to_string(h) + " is not in 1..32768 per side");
  pixels.resize(3 * static_cast<size_t>(w) * h);
  for (size_t i = 0; i < pixels.size(); i += 3) pixels[i] = fill.r, pixels[i + 1] = fill.g, pixels[i + 2] = fill.b;
}

long Image::count_not(Color c) const {
  long n = 0;
  for (size_t i = 0; i < pixels.size(); i += 3) n += pixels[i] != c.r || pixels[i + 1] != c.g || pixels[i + 2] != c.b;
  return n;
}

namespace {

void png_append(png_structp png, png_bytep data, png_size_t size) {
  static_cast<std::string*>(png_get_io_ptr(png))->append(reinterpret_cast<const char*>(data), size);
}
void png_no_flush(png_structp) {}
void png_no_warning(png_structp, png_const_charp) {}

// libpng reports errors by longjmp; this frame holds no object with a destructor between the
// setjmp and the calls that may jump (the output string lives in the caller).
bool encode_png_into(const Image& image, std::string* bytes) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, png_no_warning);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, bytes, png_append, png_no_flush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Up filter + run-length deflate: rendered pictures are mostly flat runs; 1920x1080 encodes in
  // about 20 ms instead of 120 ms (adaptive filters, level 6) for files about a quarter larger.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
  png_set_compression_strategy(png, Z_RLE);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, const_cast<png_bytep>(&image.pixels[3 * static_cast<size_t>(y) * image.width]));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// \throw InvalidInput "<encoder>: ..." for an empty image or a pixel buffer of the wrong size.
void check_encodable(const Image& image, const char* encoder) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != 3 * static_cast<size_t>(image.width) * image.height)
    throw InvalidInput(std::string(encoder) + ": the image is empty or its pixel buffer has the wrong size");
}

}  // namespace

std::string encode_png(const Image& image) {
  check_encodable(image, "encode_png");
  std::string bytes;
  if (!encode_png_into(image, &bytes)) throw IoError("PNG encoding failed (libpng)");
  return bytes;
}

void write_png(const std::filesystem::path& path, const Image& image) {
  write_file_atomically(path, encode_png(image));
}

std::string encode_jpeg(const Image& image, int quality) {
  check_encodable(image, "encode_jpeg");
  if (quality < 1 || quality > 100) throw InvalidInput("encode_jpeg: quality must be 1 to 100");
  std::string bytes;
  auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<size_t>(size));
  };
  if (!stbi_write_jpg_to_func(append, &bytes, image.width, image.height, 3, image.pixels.data(), quality))
    throw IoError("JPEG encoding failed (stb_image_write)");
  return bytes;
}

ImageFormat image_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".png") return ImageFormat::png;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::jpeg;
  throw InvalidInput(path.string() + ": an image is written as .png or .jpg/.jpeg, not '" + ext + "'");
}

std::string encode_image(const Image& image, ImageFormat format) {
  return format == ImageFormat::jpeg ? encode_jpeg(image) : encode_png(image);
}

void write_image(const std::filesystem::path& path, const Image& image) {
  write_file_atomically(path, encode_image(image, image_format_of(path)));
}

void fill_rect(Image& image, int x, int y, int w, int h, Color c) {
  const int x0 = std::max(x, 0), x1 = std::min(x + w, image.width);
  const int y0 = std::max(y, 0), y1 = std::min(y + h, image.height);
  for (int yy = y0; yy < y1; ++yy)
    for (int xx = x0; xx < x1; ++xx) image.set(xx, yy, c);
}

void blit(Image& dst, const Image& src, int x, int y) {
  const int x0 = std::max(x, 0), x1 = std::min(x + src.width, dst.width);
  const int y0 = std::max(y, 0), y1 = std::min(y + src.height, dst.height);
  if (x0 >= x1) return;
  for (int yy = y0; yy < y1; ++yy)
    std::memcpy(&dst.pixels[3 * (static_cast<size_t>(yy) * dst.width + x0)],
                &src.pixels[3 * (static_cast<size_t>(yy - y) * src.width + (x0 - x))],
                3 * static_cast<size_t>(x1 - x0));
}

}  // namespace mm
