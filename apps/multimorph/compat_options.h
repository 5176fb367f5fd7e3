#pragma once
// How meshes are made compatible, shared by `compat` and `view` (which makes plain meshes
// compatible before it serves them): the same options, registered by one function, and the
// same run of the library, so both commands mean the same by them.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/compat/make_compatible.h"
#include "multimorph/core/compatible_set.h"

namespace mm::cli {

struct CompatArgs {
  std::string method = "remesh";
  std::string schedule = "direct";
  std::string grid = RemeshOptions{}.grid.name;
  std::string align = "auto";
  std::string frame = "none";  //!< --register
  std::string landmarks;
  int simplify = 0;
  double max_supermesh = kMaxSupermeshVertices;
  double angle_weight = 0;  //!< 0: default_angle_weight
  bool no_fold_repair = false;
  double crease_angle = RemeshOptions{}.crease_angle_deg;
  bool normalize = false;
  bool no_measure = false;
  //! The options of one method given on the command line (another method's are refused).
  std::vector<CLI::Option*> remesh_only, overlay_only;
};

//! Registers -m/--method, --schedule, --simplify, -g/--grid, --angle-weight, --crease-angle, --no-fold-repair, --align,
//! --register, --landmarks, --normalize and --no-measure on `cmd`. Returns them (a command can tell whether any was
//! given).
std::vector<CLI::Option*> add_compat_options(CLI::App& cmd, CompatArgs& args);

//! The library's options for `args` (the grid parsed, the landmarks file read for `names`).
//! \throw InvalidInput for a bad grid or an option of the other method; IoError for the landmarks file.
CompatOptions compat_options(const CompatArgs& args, const std::vector<std::string>& names);

//! The inputs as read, their object names and the compatible set made of them.
struct CompatRun {
  std::vector<TriMesh> inputs;     //!< as read (make_compatible orients them where needed)
  std::vector<std::string> names;  //!< object_names of the paths
  CompatibleSet set;
  CompatReport report;
};

//! Reads `paths` and makes them compatible as `args` say (make_compatible), with a progress bar on
//! stderr when it is a terminal, and notes on stderr (inputs re-oriented, outputs in frames far apart).
//! \throw InvalidInput for options that do not apply (--simplify without overlay, a bad grid or
//! landmark list); IoError for a file problem; TopologyError for an unsuitable mesh; SolverError when a map fails.
CompatRun run_compat(const CompatArgs& args, const std::vector<std::filesystem::path>& paths);

//! The summary `compat` prints on stdout: sizes, overlay passes, the per-input quality table.
void print_compat_report(const CompatibleSet& set, const CompatReport& report, bool measured);

}  // namespace mm::cli
