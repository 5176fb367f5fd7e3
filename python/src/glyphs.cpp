// Glyphs: a CSV table drawn as blended shapes (mm::draw_glyphs, as `multimorph glyphs`).
#include "multimorph/render/glyphs.h"

#include "bindings.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/csv.h"

namespace mm::python {
namespace {

// {column: object} or "COL=OBJECT,..." as on the command line.
std::vector<GlyphAttribute> attributes_from(py::handle columns) {
  if (py::isinstance<py::str>(columns)) return parse_glyph_attributes(columns.cast<std::string>());
  if (!py::isinstance<py::dict>(columns))
    throw py::type_error("columns: expected {column: object} or 'COL=OBJECT,...'");
  std::vector<GlyphAttribute> out;
  for (const auto& [column, object] : columns.cast<py::dict>())
    out.push_back({column.cast<std::string>(), object.cast<std::string>()});
  return out;
}

}  // namespace

void bind_glyphs(py::module_& m) {
  const GlyphOptions d;
  m.def(
      "glyphs",
      [](const PySet& set, const std::filesystem::path& csv, py::handle columns, const std::string& format,
         const std::string& label, const std::string& layout, const std::string& sort, int grid_columns,
         py::handle page, const std::string& normalize, const std::string& mode, py::handle base,
         const std::string& method, const std::string& title, bool legend, int width, int height, double azimuth,
         double elevation) {
        GlyphOptions o;
        o.attributes = attributes_from(columns);
        o.weights.normalization = parse_normalization(normalize);
        o.blend = blend_options_from(set.set, mode, base, false, method, py::none());
        o.layout = parse_glyph_layout(layout);
        if (auto* grid = std::get_if<GridLayout>(&o.layout)) {
          if (!page.is_none()) throw InvalidInput("page applies to layout='xy:XCOL,YCOL'");
          grid->columns = grid_columns;
          grid->sort_column = sort;
        } else {
          if (!sort.empty()) throw InvalidInput("sort applies to layout='grid'");
          if (!page.is_none()) {
            const std::vector<double> wh = doubles_from(page, "page", 2);
            auto& xy = std::get<ScatterLayout>(o.layout);
            xy.width = static_cast<int>(wh[0]), xy.height = static_cast<int>(wh[1]);
          }
        }
        o.label_column = label;
        o.title = title;
        o.legend = legend;
        o.tile.width = width, o.tile.height = height, o.tile.azimuth_deg = azimuth, o.tile.elevation_deg = elevation;
        const std::string fmt = format;
        const GlyphFormat f = glyph_format_of("glyphs." + fmt);
        std::string bytes;
        {
          py::gil_scoped_release unlocked;
          bytes = draw_glyphs(set.set, read_csv(csv), o, f).bytes;
        }
        return py::bytes(bytes);
      },
      py::arg("set"), py::arg("csv"), py::arg("columns"), py::kw_only(), py::arg("format") = "png",
      py::arg("label") = "", py::arg("layout") = "grid", py::arg("sort") = "", py::arg("grid_columns") = 0,
      py::arg("page") = py::none(), py::arg("normalize") = "minmax", py::arg("mode") = "relative", py::arg("base") = 0,
      py::arg("method") = "linear", py::arg("title") = "", py::arg("legend") = true, py::arg("width") = d.tile.width,
      py::arg("height") = d.tile.height, py::arg("azimuth") = d.tile.azimuth_deg,
      py::arg("elevation") = d.tile.elevation_deg,
      "A CSV table drawn as glyphs, one blend of the set per record (as `multimorph glyphs`): the bytes of a png, "
      "svg or html page. columns: {column: object} or 'COL=OBJECT,...' (each attribute's object at its maximum; "
      "the base is the neutral shape). layout: 'grid' (sort by a column, grid_columns a row) or 'xy:XCOL,YCOL' "
      "(page=(W, H) the plot area). normalize: minmax, rank or none. width, height: one glyph. Raises IoError for a "
      "malformed file, InvalidInput for a bad cell (naming its line and column), column, object or option.");
}

}  // namespace mm::python
