// multimorph blend SET.glb|MESH... [--mode relative|average|mean] [--base NAME] [--base-weight-counts]
//   (--weights W | --polygon X,Y [--coords K] [--clamp] | --tetra X,Y,Z | --polyhedron X,Y,Z
//    | --csv FILE --row K --columns a,b,c) [--mask NAME=FILE]... -o OUT
#include <cstdio>
#include <map>
#include <sstream>

#include "cli.h"
#include "set_input.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"

namespace mm::cli {
namespace {

namespace fs = std::filesystem;

// Values for the entries of a list: N (one per object) or, in relative mode, N-1 (the targets).
std::vector<double> per_object(const std::vector<double>& values, const CompatibleSet& set, const BlendOptions& bo,
                               const std::string& what) {
  const int n = set.num_objects();
  if (static_cast<int>(values.size()) == n) return values;
  if (bo.mode == BlendMode::relative && !bo.base_weight_counts && static_cast<int>(values.size()) == n - 1) {
    std::vector<double> w(n, 0.0);
    for (int i = 0, j = 0; i < n; ++i)
      if (i != bo.base) w[i] = values[j++];
    return w;
  }
  throw InvalidInput(what + ": " + std::to_string(values.size()) + " entries for " + std::to_string(n) +
                     " objects (give one per object" +
                     (bo.mode == BlendMode::relative ? std::string(", or one per object other than the base") : "") + ")");
}

}  // namespace

void add_blend_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    std::string mode = "relative";
    std::string base;
    bool base_weight_counts = false;
    std::string weights, polygon, tetra, polyhedron, coords;
    bool clamp = false;
    std::string csv, columns;
    int row = -1;
    bool raw = false;
    std::vector<std::string> masks;
    std::string output;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("blend", "Blend a compatible set by weights (relative, average or mean) and write the result");
  cmd->add_option("inputs", opt->inputs, "A set file (.glb from 'compat') or compatible mesh files (one connectivity)")->required();
  cmd->add_option("--mode", opt->mode, "relative: base + sum w_i (T_i - base); average: sum w_i T_i / sum w_i; mean: weights ignored")
      ->check(CLI::IsMember({"relative", "average", "mean"}))
      ->capture_default_str();
  cmd->add_option("--base", opt->base, "Base object by name (relative mode; default: the first)");
  cmd->add_flag("--base-weight-counts", opt->base_weight_counts,
                "Relative mode: the base's weight counts, weights normalized over all objects");
  auto* w = cmd->add_option("--weights", opt->weights, "Weights by position '0.25,0.25,0.5' or by name 'cube=0.25,G=0.5'");
  auto* p = cmd->add_option("--polygon", opt->polygon, "Point X,Y of the regular n-gon morphing space (object i at 90+360i/n degrees)");
  auto* t = cmd->add_option("--tetra", opt->tetra, "Point X,Y,Z of the tetrahedron morphing space (4 objects; object 0 at (0,0,1))");
  auto* h = cmd->add_option("--polyhedron", opt->polyhedron, "Point X,Y,Z of the regular-solid morphing space (4, 6, 8, 12 or 20 objects)");
  auto* c = cmd->add_option("--csv", opt->csv, "Weights from one record of a CSV table (header line of column names)");
  cmd->add_option("--coords", opt->coords,
                  "Coordinates: wachspress (default), mean-value, discrete-harmonic (2D only)");
  cmd->add_flag("--clamp", opt->clamp, "Move a point outside the morphing space to its nearest boundary point");
  auto* r = cmd->add_option("--row", opt->row, "CSV record, counted from 0 after the header")->check(CLI::NonNegativeNumber);
  auto* cols = cmd->add_option("--columns", opt->columns, "CSV columns, one per object (or per target), '-' for none");
  cmd->add_flag("--raw", opt->raw, "CSV: use the values as they are instead of min/max normalizing each column");
  cmd->add_option("--mask", opt->masks, "NAME=FILE: limit a target to the vertices of a mask file (repeatable)")
      ->expected(1)
      ->take_all();
  cmd->add_option("-o,--output", opt->output, "Output mesh file (any writable format, from the extension)")->required();
  for (auto* a : {w, p, t, h, c})
    for (auto* b : {w, p, t, h, c})
      if (a != b) a->excludes(b);
  c->needs(r)->needs(cols);
  r->needs(c);
  cols->needs(c);

  cmd->callback([opt, &result] {
    std::vector<fs::path> inputs(opt->inputs.begin(), opt->inputs.end());
    if (!opt->csv.empty()) inputs.push_back(opt->csv);
    std::vector<std::pair<std::string, std::string>> mask_files;
    for (const std::string& m : opt->masks) {
      const size_t eq = m.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == m.size())
        throw InvalidInput("--mask expects NAME=FILE, got '" + m + "'");
      mask_files.push_back({m.substr(0, eq), m.substr(eq + 1)});
      inputs.push_back(m.substr(eq + 1));
    }
    refuse_overwriting_inputs(opt->output, inputs);

    const CompatibleSet set = load_set(opt->inputs);
    const int n = set.num_objects();
    BlendOptions bo;
    bo.mode = parse_blend_mode(opt->mode);
    bo.base = opt->base.empty() ? 0 : set.index_of(opt->base);
    bo.base_weight_counts = opt->base_weight_counts;
    if (bo.base_weight_counts && bo.mode != BlendMode::relative)
      throw InvalidInput("--base-weight-counts applies to relative mode only");

    std::vector<double> weights(n, 0.0);
    const bool have_weights = !opt->weights.empty() || !opt->polygon.empty() || !opt->tetra.empty() ||
                              !opt->polyhedron.empty() || !opt->csv.empty();
    if (!opt->coords.empty() && opt->polygon.empty() && opt->polyhedron.empty())
      throw InvalidInput("--coords applies to --polygon and --polyhedron");
    if (opt->clamp && opt->polygon.empty() && opt->tetra.empty() && opt->polyhedron.empty())
      throw InvalidInput("--clamp applies to --polygon, --tetra and --polyhedron");
    if (!opt->weights.empty()) {
      weights = parse_weights(opt->weights, set.names,
                              bo.mode == BlendMode::relative && !bo.base_weight_counts ? bo.base : -1);
    } else if (!opt->polygon.empty()) {
      const auto xy = parse_point(opt->polygon, 2, "--polygon");
      MorphingSpaceOptions mo{.clamp = opt->clamp};
      if (!opt->coords.empty()) mo.coordinates = parse_polygon_coordinates(opt->coords);
      const auto sw = polygon_weights(n, {xy[0], xy[1]}, mo);
      weights = sw.weights;
      std::printf("point %s in the %s, %s coordinates", point_text(xy).c_str(),
                  n == 2 ? "segment of 2 objects" : (std::to_string(n) + "-gon").c_str(), to_string(mo.coordinates).c_str());
      if (sw.clamped) std::printf(": outside, clamped to %s", point_text({sw.point.x(), sw.point.y()}).c_str());
      std::printf("\n");
    } else if (!opt->tetra.empty() || !opt->polyhedron.empty()) {
      const bool tetra = !opt->tetra.empty();
      const auto xyz = parse_point(tetra ? opt->tetra : opt->polyhedron, 3, tetra ? "--tetra" : "--polyhedron");
      if (tetra && n != 4)
        throw InvalidInput("--tetra needs exactly 4 objects, the set has " + std::to_string(n) + " (see --polyhedron)");
      PolyhedronSpaceOptions po{.clamp = opt->clamp};
      if (!opt->coords.empty()) po.coordinates = parse_polyhedron_coordinates(opt->coords);
      const auto sw = polyhedron_weights(n, {xyz[0], xyz[1], xyz[2]}, po);
      weights = sw.weights;
      std::printf("point %s in the %s", point_text(xyz).c_str(),
                  n == 4 ? "tetrahedron" : ("regular solid of " + std::to_string(n) + " vertices, " + to_string(po.coordinates) +
                                            " coordinates").c_str());
      if (sw.clamped) std::printf(": outside, clamped to %s", point_text({sw.point.x(), sw.point.y(), sw.point.z()}).c_str());
      std::printf("\n");
    } else if (!opt->csv.empty()) {
      const DataTable table = read_csv(opt->csv);
      std::vector<std::string> columns;
      std::stringstream s(opt->columns);
      for (std::string col; std::getline(s, col, ',');) columns.push_back(col);
      const auto values = record_weights(table, opt->row, columns, {.normalize = !opt->raw});
      weights = per_object(values, set, bo, "--columns");
      std::printf("record %d of %s, %s\n", opt->row, opt->csv.c_str(), opt->raw ? "raw values" : "min/max normalized");
    } else if (bo.mode != BlendMode::mean) {
      throw InvalidInput("no weights: give --weights, --polygon, --tetra, --polyhedron or --csv (or --mode mean)");
    }

    for (const auto& [name, file] : mask_files) {
      const int i = set.index_of(name);
      if (bo.masks.empty()) bo.masks.resize(n);
      if (!bo.masks[i].empty()) throw InvalidInput("--mask: two masks for '" + name + "'");
      bo.masks[i] = vertex_mask(set.mesh(bo.base), read_mask(file));
    }

    const TriMesh mesh = blend(set, weights, bo);

    std::string line = "weights (" + to_string(bo.mode);
    if (bo.mode == BlendMode::relative) line += ", base " + set.names[bo.base];
    if (bo.base_weight_counts) line += ", base weight counts";
    line += "):";
    if (bo.mode == BlendMode::mean && !have_weights) line += " every object 1/" + std::to_string(n);
    for (int i = 0; i < n && (have_weights || bo.mode != BlendMode::mean); ++i) {
      line += " " + set.names[i] + "=" + fmt(weights[i]);
      if (bo.mode == BlendMode::relative && i == bo.base && !bo.base_weight_counts) line += " (base, ignored)";
    }
    if (bo.mode == BlendMode::mean && have_weights) line += " (ignored in mean mode)";
    std::printf("%s\n", line.c_str());
    for (const auto& [name, file] : mask_files) std::printf("mask %s: %s\n", name.c_str(), file.c_str());

    write_mesh(opt->output, mesh);
    std::printf("wrote %s (%d vertices, %d faces)\n", opt->output.c_str(), mesh.num_vertices(), mesh.num_faces());
    result = kOk;
  });
}

}  // namespace mm::cli
