#pragma once
// Pieces shared by the commands that read a compatible set and weights (blend, render, and
// view, which answers the same requests over HTTP).
#include <CLI/CLI.hpp>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "multimorph/anim/keyframes.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/weight_source.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/io/read_set.h"

namespace mm::cli {

//! `dims` comma-separated finite numbers. \throw InvalidInput "<option>: ..." otherwise.
std::vector<double> parse_point(const std::string& text, int dims, const std::string& option);

//! mm::read_set with the command's reading options; the readers' notes go to stderr unless quiet.
CompatibleSet load_set(const std::vector<std::string>& inputs, bool quiet = false);

//! The options that say how a set is blended: mode, base, masks and one way of giving weights
//! (--weights, --polygon, --tetra, --polyhedron, --csv). blend and render register them with
//! add_weight_options, so they mean the same in both.
struct WeightArgs {
  std::string mode = "relative";
  std::string method = "linear";
  std::string base;
  bool base_weight_counts = false;
  std::string weights, polygon, tetra, polyhedron, coords;
  bool clamp = false;
  std::string csv, columns;
  int row = -1;
  bool raw = false;
  std::vector<std::string> masks;       //!< NAME=FILE
  std::vector<std::string> inbetweens;  //!< NAME=TARGET@W
  std::string inbetween_path = "linear";

  //! Whether one of the ways of giving weights was used.
  [[nodiscard]] bool given() const;
  //! The files these options read (the CSV table, the mask files): outputs must not overwrite them.
  [[nodiscard]] std::vector<std::filesystem::path> files() const;
};

//! Registers the WeightArgs options on `cmd`, the weight choices mutually exclusive.
//! Returns the options that give weights (for a command's own excludes()).
std::vector<CLI::Option*> add_weight_options(CLI::App& cmd, WeightArgs& args);
//! Registers the path options alone: --method (named `method_option`), --inbetween,
//! --inbetween-path. add_weight_options includes them; `view`, whose weights come from the page,
//! takes only these, its blend method as --blend-method (its --method is compat's).
void add_path_options(CLI::App& cmd, WeightArgs& args, const std::string& method_option = "--method");

//! Mode, base, base-weight-counts and masks (mask files read) for `set`.
//! \throw InvalidInput for an unknown base, a mask option that is not NAME=FILE, two masks for one
//! object, --base-weight-counts outside relative mode; IoError for a mask file.
BlendOptions blend_options(const WeightArgs& args, const CompatibleSet& set);

//! The weight source the options give (files read, option combinations checked).
WeightSource weight_source(const WeightArgs& args, const CompatibleSet& set);

//! #N weights from the weight options (mm::resolve_weights); a point of a morphing space or a CSV
//! record is reported with one line on stdout. With none given: the base object alone when `base_when_none`, else an
//! error (mean mode needs none). \throw InvalidInput for bad values or options that do not apply.
std::vector<double> resolve_weights(const WeightArgs& args, const CompatibleSet& set, const BlendOptions& blend,
                                    bool base_when_none);

//! Prints "weights (MODE, base NAME): a=... b=..." and one line per mask on stdout.
void print_weights(const WeightArgs& args, const CompatibleSet& set, const BlendOptions& blend,
                   const std::vector<double>& weights);

//! blend's --crease default: output normals sharp across edges bent by more than this (degrees).
inline constexpr double kDefaultCreaseDeg = 30.0;

//! What `blend -o OUTPUT` writes: blend(set, weights, options), with normals creased at
//! `crease_deg` (none: positions and triangles only), in the format of OUTPUT's extension.
//! Returns the mesh. \throw as blend and write_mesh.
TriMesh write_blend(const std::filesystem::path& output, const CompatibleSet& set, std::span<const double> weights,
                    const BlendOptions& options, std::optional<double> crease_deg);
//! The bytes write_blend writes to blend.FORMAT. \throw as blend and encode_mesh.
std::string encode_blend(const CompatibleSet& set, std::span<const double> weights, const BlendOptions& options,
                         std::optional<double> crease_deg, const std::string& format);
//! The same bytes for a blend already made (`view` keeps the rigid method's preparation between
//! requests). \throw as encode_mesh.
std::string encode_blended(const TriMesh& mesh, std::optional<double> crease_deg, const std::string& format);

//! animate's --fps default (also the rate an animated glTF is resampled at where it must be).
inline constexpr double kDefaultFps = 30.0;

//! \throw InvalidInput "<source>: an animation needs at least two keys to play, it has K".
void require_playable(const Animation& animation, const std::string& source);

}  // namespace mm::cli
