#pragma once
//! Glyphs (REFERENCE §10, Müller and Alexa): a table of data drawn as a picture of blended shapes.
//! The set's base object is the neutral shape; each attribute (a column of the table) is mapped
//! to one object that shows it at its maximum; a record's normalized values are the weights of
//! those objects, and each record is drawn as one glyph. Every glyph shares one camera, one
//! frame (the box around every glyph of the page) and one light, so sizes compare.
//!
//! The page, top to bottom: a title; a legend (the base alone, and each attribute at its maximum
//! with the column's name, its object and its range); the glyphs in a grid or a scatter plot, each
//! with its label below. Written as PNG, as SVG (text as `<text>`, each glyph a PNG `<image>`) or
//! as HTML (the SVG, with a record's values shown when the pointer is on its glyph). The same
//! input gives the same bytes; glyphs are rendered in parallel a batch at a time and streamed
//! into the page, so a thousand glyphs need the page and one batch of pictures, not a thousand.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/data_table.h"
#include "multimorph/core/progress.h"
#include "multimorph/render/glyph_layout.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"

namespace mm {

//! One attribute: a column of the table and the object of the set that shows it at its maximum.
struct GlyphAttribute {
  std::string column;
  std::string object;
};

//! "COL=OBJECT,COL=OBJECT,...". \throw InvalidInput for an empty list or an entry of another form.
[[nodiscard]] std::vector<GlyphAttribute> parse_glyph_attributes(std::string_view text);

//! Glyphs in rows, left to right.
struct GridLayout {
  int columns = 0;          //!< 0: the most nearly square block (grid_columns)
  std::string sort_column;  //!< empty: the table's order; else ascending by this column (numbers
                            //!< where every cell is one, else text), ties in the table's order
};
//! A scatter plot: two columns give each glyph's point (a map: longitude, latitude; y up).
struct ScatterLayout {
  std::string x_column, y_column;
  int width = 0, height = 0;  //!< the plot area in pixels; 0: room for about 2 × the glyphs' cells
};
using GlyphLayout = std::variant<GridLayout, ScatterLayout>;

//! "grid" or "xy:XCOL,YCOL". \throw InvalidInput otherwise.
[[nodiscard]] GlyphLayout parse_glyph_layout(std::string_view text);

struct GlyphOptions {
  std::vector<GlyphAttribute> attributes;  //!< at least one; each object at most once, not the base
  DataWeightOptions weights;               //!< how a column's values become weights
  //! How weights become shapes (blend's modes and methods); blend.base is the neutral object.
  //! Each glyph's weights: the base 1 (ignored in relative mode; in average mode the neutral
  //! shape counts once, so a record at every minimum is the base), each attribute's object its
  //! normalized value, every other object 0.
  BlendOptions blend;
  GlyphLayout layout = GridLayout{};
  std::string label_column;  //!< each glyph's label; empty: its record number (as blend --row counts)
  std::string title;         //!< empty: "<table source>: N records"
  //! One glyph's picture (size, view, colours, supersampling); its frame is set by the page.
  RenderOptions tile{.width = 128, .height = 128};
  bool legend = true;
  Color text_color{40, 40, 40};
  int batch = 32;  //!< glyphs rendered at once (in parallel): the pictures held in memory
};

//! One picture of the page: a glyph of a record, or a legend entry.
struct GlyphTile {
  int x = 0, y = 0;                  //!< top-left pixel of its picture
  std::vector<double> weights;       //!< #N, as blend takes them
  int record = -1;                   //!< the record it shows; -1: a legend entry
  std::vector<std::string> caption;  //!< lines under the picture (the label; a legend's column, object, range)
  std::string values;                //!< a record's cells, "column: value" a line (the HTML's hover)
};

//! A line of text on the page: the title, the scatter plot's axes.
struct PageText {
  double x = 0.0, y = 0.0;  //!< left and top of the line
  std::string text;
  double pixels = 12.0;  //!< font size as draw_text takes it
  std::string role;      //!< "title", "subtitle", "axis": the SVG's class
};

//! Everything that goes on the page, before any rendering.
struct GlyphPage {
  int width = 0, height = 0;
  RenderOptions tile;            //!< each picture's options, the common frame set
  std::vector<GlyphTile> tiles;  //!< legend entries first, then the records in table order
  std::vector<PageText> texts;
  double caption_pixels = 12.0;       //!< font size of the captions
  int caption_gap = 4;                //!< pixels between a picture and its caption
  std::vector<PageRect> outlines;     //!< thin frames: the scatter plot's area
  std::optional<PageRect> plot_area;  //!< scatter: the area the points are scaled into
  Footprint footprint;                //!< scatter: what one glyph covers around its point
  int overlaps = 0;                   //!< scatter: pairs of glyphs that still overlap (a crowded area)
  int records = 0;
};

//! The largest page: 100 megapixels, 32768 pixels a side (what Image holds).
inline constexpr double kMaxGlyphPagePixels = 1e8;

//! Weights for every record, the common frame (blending every tile once to bound them), and
//! where each tile and text goes.
//! \throw InvalidInput for an unknown column or object, an object given twice or the base as an
//! attribute, a used cell that is missing or not a number ("<source>:<line>: record R, column 'C':
//! ..."), an empty table, a page beyond kMaxGlyphPagePixels, tile options as render; as blend.
[[nodiscard]] GlyphPage plan_glyph_page(const CompatibleSet& set, const DataTable& table, const GlyphOptions& options);

//! Renders every tile of `page`, options.batch at a time in parallel, each exactly as
//! MeshRenderer(blend(set, weights, options.blend)).render(page.tile) (what `render` draws), and
//! hands each picture to `sink` in the page's order (so output does not depend on scheduling).
void render_glyph_tiles(const CompatibleSet& set, const GlyphPage& page, const GlyphOptions& options,
                        const std::function<void(size_t tile, const Image& picture)>& sink,
                        const ProgressCallback& progress = {});

enum class GlyphFormat { png, svg, html };
//! By the path's extension: .png, .svg, .html or .htm (any case).
//! \throw InvalidInput "<path>: ..." for another one.
[[nodiscard]] GlyphFormat glyph_format_of(const std::filesystem::path& path);

//! The page drawn as one image (what the PNG holds).
[[nodiscard]] Image draw_glyph_page(const CompatibleSet& set, const GlyphPage& page, const GlyphOptions& options,
                                    const ProgressCallback& progress = {});
//! The page's bytes in `format`.
[[nodiscard]] std::string encode_glyph_page(const CompatibleSet& set, const GlyphPage& page,
                                            const GlyphOptions& options, GlyphFormat format,
                                            const ProgressCallback& progress = {});

//! A table drawn as glyphs: the page and its bytes.
struct GlyphPicture {
  GlyphPage page;
  std::string bytes;
};
//! plan_glyph_page, then encode_glyph_page. \throw as those.
[[nodiscard]] GlyphPicture draw_glyphs(const CompatibleSet& set, const DataTable& table, const GlyphOptions& options,
                                       GlyphFormat format, const ProgressCallback& progress = {});

}  // namespace mm
