// Pieces shared by the commands that read a compatible set and weights (moved from cmd_blend.cpp).
#include "set_input.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "cli.h"
#include "multimorph/blend/masks.h"
#include "multimorph/blend/weight_source.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/csv.h"
#include "multimorph/io/read_set.h"
#include "multimorph/io/write_mesh.h"

namespace mm::cli {

namespace fs = std::filesystem;

std::vector<double> parse_point(const std::string& text, int dims, const std::string& option) {
  std::vector<double> xs;
  std::stringstream s(text);
  for (std::string part; std::getline(s, part, ',');) {
    try {
      size_t used = 0;
      const double x = std::stod(part, &used);
      while (used < part.size() && std::isspace(static_cast<unsigned char>(part[used]))) ++used;
      if (used != part.size() || !std::isfinite(x)) throw std::invalid_argument(part);
      xs.push_back(x);
    } catch (const std::exception&) {
      throw InvalidInput(option + ": '" + part + "' is not a finite number");
    }
  }
  if (static_cast<int>(xs.size()) != dims)
    throw InvalidInput(option + " expects " + std::to_string(dims) + " comma-separated numbers, got '" + text + "'");
  return xs;
}

CompatibleSet load_set(const std::vector<std::string>& inputs, bool quiet) {
  std::vector<std::string> notes;
  CompatibleSet set = read_set(std::vector<fs::path>(inputs.begin(), inputs.end()), read_options(), &notes);
  if (!quiet)
    for (const std::string& note : notes) std::fprintf(stderr, "%s\n", note.c_str());
  return set;
}

namespace {

// NAME=FILE pairs of --mask. \throw InvalidInput for another form.
std::vector<std::pair<std::string, std::string>> mask_files(const WeightArgs& args) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const std::string& m : args.masks) {
    const size_t eq = m.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == m.size())
      throw InvalidInput("--mask expects NAME=FILE, got '" + m + "'");
    files.push_back({m.substr(0, eq), m.substr(eq + 1)});
  }
  return files;
}

}  // namespace

bool WeightArgs::given() const {
  return !weights.empty() || !polygon.empty() || !tetra.empty() || !polyhedron.empty() || !csv.empty();
}

std::vector<fs::path> WeightArgs::files() const {
  std::vector<fs::path> out;
  if (!csv.empty()) out.push_back(csv);
  for (const auto& [name, file] : mask_files(*this)) out.push_back(file);
  return out;
}

void add_path_options(CLI::App& cmd, WeightArgs& a, const std::string& method_option) {
  cmd.add_option(method_option, a.method,
                 "linear: each vertex on a straight line (blend shapes); rigid: each triangle's rotation blended, "
                 "then one Poisson solve (turns and bends keep their volume)")
      ->check(CLI::IsMember({"linear", "rigid"}))
      ->capture_default_str();
  cmd.add_option("--inbetween", a.inbetweens,
                 "NAME=TARGET@W: object NAME is TARGET's shape at weight W in (0, 1); TARGET's delta follows the "
                 "path through its in-betweens (repeatable)")
      ->expected(1)
      ->take_all();
  cmd.add_option("--inbetween-path", a.inbetween_path,
                 "The path through a target's in-betweens: linear (straight segments) or smooth (a Catmull-Rom "
                 "curve through them)")
      ->check(CLI::IsMember({"linear", "smooth"}))
      ->capture_default_str();
}

std::vector<CLI::Option*> add_weight_options(CLI::App& cmd, WeightArgs& a) {
  cmd.add_option("--mode", a.mode,
                 "relative: base + sum w_i (T_i - base); average: sum w_i T_i / sum w_i; mean: weights ignored")
      ->check(CLI::IsMember({"relative", "average", "mean"}))
      ->capture_default_str();
  cmd.add_option("--base", a.base, "Base object by name (relative mode; default: the first)");
  cmd.add_flag("--base-weight-counts", a.base_weight_counts,
               "Relative mode: the base's weight counts, weights normalized over all objects");
  auto* w = cmd.add_option("--weights", a.weights, "Weights by position '0.25,0.25,0.5' or by name 'cube=0.25,G=0.5'");
  auto* p = cmd.add_option("--polygon", a.polygon,
                           "Point X,Y of the regular n-gon morphing space (object i at 90+360i/n degrees)");
  auto* t = cmd.add_option("--tetra", a.tetra,
                           "Point X,Y,Z of the tetrahedron morphing space (4 objects; object 0 at (0,0,1))");
  auto* h = cmd.add_option("--polyhedron", a.polyhedron,
                           "Point X,Y,Z of the regular-solid morphing space (4, 6, 8, 12 or 20 objects)");
  auto* c = cmd.add_option("--csv", a.csv, "Weights from one record of a CSV table (header line of column names)");
  cmd.add_option("--coords", a.coords, "Coordinates: wachspress (default), mean-value, discrete-harmonic (2D only)");
  cmd.add_flag("--clamp", a.clamp, "Move a point outside the morphing space to its nearest boundary point");
  auto* r =
      cmd.add_option("--row", a.row, "CSV record, counted from 0 after the header")->check(CLI::NonNegativeNumber);
  auto* cols = cmd.add_option("--columns", a.columns, "CSV columns, one per object (or per target), '-' for none");
  cmd.add_flag("--raw", a.raw, "CSV: use the values as they are instead of min/max normalizing each column");
  cmd.add_option("--mask", a.masks, "NAME=FILE: limit a target to the vertices of a mask file (repeatable)")
      ->expected(1)
      ->take_all();
  add_path_options(cmd, a);
  const std::vector<CLI::Option*> choices = {w, p, t, h, c};
  for (auto* x : choices)
    for (auto* y : choices)
      if (x != y) x->excludes(y);
  c->needs(r)->needs(cols);
  r->needs(c);
  cols->needs(c);
  return choices;
}

BlendOptions blend_options(const WeightArgs& a, const CompatibleSet& set) {
  BlendOptions bo;
  bo.mode = parse_blend_mode(a.mode);
  bo.base = a.base.empty() ? 0 : set.index_of(a.base);
  bo.base_weight_counts = a.base_weight_counts;
  bo.method = parse_blend_method(a.method);
  if (bo.method == BlendMethod::rigid && !a.masks.empty()) throw InvalidInput("--mask applies to --method linear");
  if (bo.base_weight_counts && bo.mode != BlendMode::relative)
    throw InvalidInput("--base-weight-counts applies to relative mode only");
  for (const auto& [name, file] : mask_files(a)) {
    const int i = set.index_of(name);
    if (bo.masks.empty()) bo.masks.resize(set.num_objects());
    if (!bo.masks[i].empty()) throw InvalidInput("--mask: two masks for '" + name + "'");
    bo.masks[i] = vertex_mask(set.mesh(bo.base), read_mask(file));
  }
  for (const std::string& b : a.inbetweens) bo.inbetweens.push_back(parse_inbetween(b, set));
  check_inbetweens(set.num_objects(), bo.base, bo.inbetweens);
  bo.inbetween_path = parse_inbetween_path(a.inbetween_path);
  return bo;
}

WeightSource weight_source(const WeightArgs& a, const CompatibleSet& set) {
  if (!a.coords.empty() && a.polygon.empty() && a.polyhedron.empty())
    throw InvalidInput("--coords applies to --polygon and --polyhedron");
  if (a.clamp && a.polygon.empty() && a.tetra.empty() && a.polyhedron.empty())
    throw InvalidInput("--clamp applies to --polygon, --tetra and --polyhedron");
  if (!a.weights.empty()) return WeightList{a.weights};
  if (!a.polygon.empty()) {
    const auto xy = parse_point(a.polygon, 2, "--polygon");
    PolygonPoint p{.point = {xy[0], xy[1]}, .options = {.clamp = a.clamp}};
    if (!a.coords.empty()) p.options.coordinates = parse_polygon_coordinates(a.coords);
    return p;
  }
  if (!a.tetra.empty() || !a.polyhedron.empty()) {
    const bool tetra = !a.tetra.empty();
    const auto xyz = parse_point(tetra ? a.tetra : a.polyhedron, 3, tetra ? "--tetra" : "--polyhedron");
    if (tetra && set.num_objects() != 4)
      throw InvalidInput("--tetra needs exactly 4 objects, the set has " + std::to_string(set.num_objects()) +
                         " (see --polyhedron)");
    PolyhedronPoint p{.point = {xyz[0], xyz[1], xyz[2]}, .options = {.clamp = a.clamp}};
    if (!a.coords.empty()) p.options.coordinates = parse_polyhedron_coordinates(a.coords);
    return p;
  }
  if (!a.csv.empty()) {
    TableRecord r{.table = read_csv(a.csv), .record = a.row, .columns = {}, .options = {}};
    if (a.raw) r.options.normalization = Normalization::none;
    std::stringstream s(a.columns);
    for (std::string col; std::getline(s, col, ',');) r.columns.push_back(col);
    return r;
  }
  return std::monostate{};
}

std::vector<double> resolve_weights(const WeightArgs& a, const CompatibleSet& set, const BlendOptions& bo,
                                    bool base_when_none) {
  if (!a.given() && bo.mode != BlendMode::mean && !base_when_none)
    throw InvalidInput("no weights: give --weights, --polygon, --tetra, --polyhedron or --csv (or --mode mean)");
  const ResolvedWeights resolved = mm::resolve_weights(weight_source(a, set), set, bo);
  if (!resolved.origin.empty()) std::printf("%s\n", resolved.origin.c_str());
  return resolved.weights;
}

void print_weights(const WeightArgs& a, const CompatibleSet& set, const BlendOptions& bo,
                   const std::vector<double>& weights) {
  (void)relative_coefficients(weights, bo);  // an error (Σ w = 0 in average mode) before any line
  std::printf("%s\n", describe_weights(set, bo, weights, a.given()).c_str());
  for (const auto& [name, file] : mask_files(a)) std::printf("mask %s: %s\n", name.c_str(), file.c_str());
}

TriMesh write_blend(const fs::path& output, const CompatibleSet& set, std::span<const double> weights,
                    const BlendOptions& options, std::optional<double> crease_deg) {
  TriMesh mesh = blend(set, weights, options);
  WriteOptions write;
  write.crease_angle_deg = crease_deg;
  write_mesh(output, mesh, write);
  return mesh;
}

std::string encode_blend(const CompatibleSet& set, std::span<const double> weights, const BlendOptions& options,
                         std::optional<double> crease_deg, const std::string& format) {
  return encode_blended(blend(set, weights, options), crease_deg, format);
}

std::string encode_blended(const TriMesh& mesh, std::optional<double> crease_deg, const std::string& format) {
  WriteOptions write;
  write.format = format;
  write.crease_angle_deg = crease_deg;
  write.name = "blend";  // as write_blend names it after blend.FORMAT
  return encode_mesh(mesh, write);
}

void require_playable(const Animation& animation, const std::string& source) {
  if (animation.keys().size() < 2)
    throw InvalidInput(source + ": an animation needs at least two keys to play, it has " +
                       std::to_string(animation.keys().size()));
}

}  // namespace mm::cli
