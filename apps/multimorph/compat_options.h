#pragma once
// How meshes are made compatible, shared by `compat` and `view` (which makes plain meshes
// compatible before it serves them): the same options, registered by one function, and the
// same run of the library, so both commands mean the same by them.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/compat/compatible_remesh.h"
#include "multimorph/core/compatible_set.h"

namespace mm::cli {

struct CompatArgs {
  std::string method = "remesh";
  std::string schedule = "direct";
  std::string grid = CompatOptions{}.grid;
  std::string align = "auto";
  std::string landmarks;
  int simplify = 0;
  double angle_weight = 0;  //!< 0: default_angle_weight
  bool no_fold_repair = false;
  double crease_angle = CompatOptions{}.crease_angle_deg;
  bool normalize = false;
  bool no_measure = false;
};

//! Registers -m/--method, --schedule, --simplify, -g/--grid, --angle-weight, --crease-angle, --no-fold-repair, --align,
//! --landmarks, --normalize and --no-measure on `cmd`. Returns them (a command can tell whether any was given).
std::vector<CLI::Option*> add_compat_options(CLI::App& cmd, CompatArgs& args);

//! The inputs as read, their object names and the compatible set made of them.
struct CompatRun {
  std::vector<TriMesh> inputs;     //!< as load_morph_input read them (re-oriented where needed)
  std::vector<std::string> names;  //!< object_names of the paths
  CompatibleSet set;
  CompatReport report;
};

//! Reads `paths` (load_morph_input) and makes them compatible as `args` say, with a progress bar
//! on stderr when it is a terminal. \throw InvalidInput for options that do not apply (--simplify
//! without overlay, a bad grid or landmark list); IoError for a file problem; TopologyError for
//! an unsuitable mesh; SolverError when a map fails.
CompatRun run_compat(const CompatArgs& args, const std::vector<std::filesystem::path>& paths);

//! The summary `compat` prints on stdout: sizes, overlay passes, the per-input quality table.
void print_compat_report(const CompatibleSet& set, const CompatReport& report, bool measured);

}  // namespace mm::cli
