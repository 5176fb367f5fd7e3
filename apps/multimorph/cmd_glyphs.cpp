// multimorph glyphs SET.glb --csv DATA.csv --columns COL=OBJECT,... [--label COL]
//   [--layout grid|xy:XCOL,YCOL] [--sort COL] [--normalize minmax|rank|none] [--mode ...] -o OUT
#include <cstdio>

#include "cli.h"
#include "image_options.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/io/csv.h"
#include "multimorph/render/glyphs.h"
#include "progress_bar.h"
#include "set_input.h"

namespace mm::cli {

void add_glyphs_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    std::string output, csv, columns, label, layout = "grid", sort, normalize = "minmax", page, title;
    std::string mode = "relative", method = "linear", base;
    int grid_columns = 0;
    bool no_legend = false;
    ImageArgs image;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "glyphs",
      "Draw a table of data as blended shapes: one glyph per record, the base the neutral shape (PNG/SVG/HTML)");
  cmd->add_option("inputs", opt->inputs, "A set (.glb from 'compat', or compatible mesh files)")->required();
  cmd->add_option("-o,--output", opt->output, "Output: .png, .svg or .html (the SVG with values on hover)")->required();
  cmd->add_option("--csv", opt->csv, "The table: a header line of column names, then one record a line")->required();
  cmd->add_option("--columns", opt->columns,
                  "COL=OBJECT,...: each attribute column and the object that shows it at its maximum")
      ->required();
  cmd->add_option("--label", opt->label, "Column printed under each glyph (default: the record number)");
  cmd->add_option("--layout", opt->layout, "grid, or xy:XCOL,YCOL (a scatter plot, e.g. longitude,latitude)")
      ->capture_default_str();
  cmd->add_option("--sort", opt->sort, "Grid: order the glyphs by this column (ascending)");
  cmd->add_option("--grid-columns", opt->grid_columns, "Grid: glyphs a row (default: a near-square block)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--page", opt->page, "Scatter: the plot area WxH in pixels (default: room for the glyphs)");
  cmd->add_option("--normalize", opt->normalize,
                  "minmax: (v-min)/(max-min); rank: rank/(records-1); none: the raw values as weights")
      ->check(CLI::IsMember({"minmax", "rank", "none"}))
      ->capture_default_str();
  cmd->add_option("--mode", opt->mode, "relative (base + sum w_i (T_i - base)), average or mean, as blend")
      ->check(CLI::IsMember({"relative", "average", "mean"}))
      ->capture_default_str();
  cmd->add_option("--method", opt->method, "linear or rigid, as blend")
      ->check(CLI::IsMember({"linear", "rigid"}))
      ->capture_default_str();
  cmd->add_option("--base", opt->base, "The neutral object (default: the set's first)");
  cmd->add_option("--title", opt->title, "Title (default: the table's file name and record count)");
  cmd->add_flag("--no-legend", opt->no_legend, "No legend row (the base and each attribute at its maximum)");
  add_image_options(*cmd, opt->image, "One glyph's size WxH (default 128x128)");

  cmd->callback([opt, &result] {
    std::vector<std::filesystem::path> inputs(opt->inputs.begin(), opt->inputs.end());
    inputs.push_back(opt->csv);
    refuse_overwriting_inputs(opt->output, inputs);
    check_output_file(opt->output);
    const GlyphFormat format = glyph_format_of(opt->output);  // before any work

    GlyphOptions go;
    go.tile = render_options(opt->image, 128, 128);
    go.attributes = parse_glyph_attributes(opt->columns);
    go.weights.normalization = parse_normalization(opt->normalize);
    go.layout = parse_glyph_layout(opt->layout);
    go.label_column = opt->label;
    go.title = opt->title;
    go.legend = !opt->no_legend;
    if (auto* grid = std::get_if<GridLayout>(&go.layout)) {
      if (!opt->page.empty()) throw InvalidInput("--page applies to --layout xy:XCOL,YCOL");
      grid->columns = opt->grid_columns;
      grid->sort_column = opt->sort;
    } else {
      if (!opt->sort.empty()) throw InvalidInput("--sort applies to --layout grid (a scatter plot places by value)");
      if (opt->grid_columns > 0) throw InvalidInput("--grid-columns applies to --layout grid");
      auto& xy = std::get<ScatterLayout>(go.layout);
      if (!opt->page.empty()) std::tie(xy.width, xy.height) = parse_size(opt->page);
    }

    const CompatibleSet set = load_set(opt->inputs);
    const DataTable table = read_csv(opt->csv);
    WeightArgs blend_args;
    blend_args.mode = opt->mode;
    blend_args.method = opt->method;
    blend_args.base = opt->base;
    go.blend = blend_options(blend_args, set);

    GlyphPicture picture;
    {
      ProgressBar bar;
      picture = draw_glyphs(set, table, go, format, bar.callback());
    }
    write_file_atomically(opt->output, picture.bytes);
    std::printf("wrote %s (%d glyphs of %d objects, %dx%d)\n", opt->output.c_str(), picture.page.records,
                set.num_objects(), picture.page.width, picture.page.height);
    if (picture.page.overlaps > 0)
      std::fprintf(stderr,
                   "multimorph: note: %d pairs of glyphs still overlap in the plot area: a larger --page or a "
                   "smaller --size spreads them\n",
                   picture.page.overlaps);
    result = kOk;
  });
}

}  // namespace mm::cli
