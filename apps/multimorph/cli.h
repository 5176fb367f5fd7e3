#pragma once
// Shared pieces of the command-line tool. The CLI holds no algorithm: it parses, calls the
// library and prints.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

#include "multimorph/core/tri_mesh.h"
#include "multimorph/io/read_mesh.h"

namespace mm::cli {

//! Documented exit codes (README "Exit codes").
enum ExitCode : int {
  kOk = 0,
  kInternal = 1,    //!< a bug or a numerical failure
  kUsage = 2,       //!< bad command line or option value
  kFileError = 3,   //!< missing, unreadable, malformed or unsupported file; unwritable output
  kUnsuitable = 4,  //!< a mesh whose topology or geometry does not suit the command
};

//! Each subcommand registers itself and sets `result` when it runs.
void add_info_command(CLI::App& app, int& result);
void add_shapes_command(CLI::App& app, int& result);
void add_demo_command(CLI::App& app, int& result);
void add_param_command(CLI::App& app, int& result);
void add_compat_command(CLI::App& app, int& result);
void add_distance_command(CLI::App& app, int& result);
void add_blend_command(CLI::App& app, int& result);
void add_animate_command(CLI::App& app, int& result);
void add_render_command(CLI::App& app, int& result);
void add_glyphs_command(CLI::App& app, int& result);
void add_view_command(CLI::App& app, int& result);

//! Maps the exception in flight to an exit code after printing "multimorph: <what>" on stderr.
int report_exception();
//! The same without printing: the exit code, and the one-line message in `message`.
int classify_exception(std::string& message);

//! Adds --importer-memory GB and --importer-time S (the budget of an import through Assimp) and
//! --weld EPS (mm::ReadOptions) to a command that reads meshes; load_mesh and read_options() use them.
void add_import_options(CLI::App& cmd);
//! The reading options the running command was given.
const ReadOptions& read_options();

//! Reads a mesh for a command (with read_options()); notes from the reader go to stderr unless quiet.
TriMesh load_mesh(const std::filesystem::path& path, bool quiet = false);

//! Reads a mesh that is to be morphed and prepares it (mm::prepare_morph_input), with a note on
//! stderr when its faces were re-oriented.
TriMesh load_morph_input(const std::filesystem::path& path);

//! Object names for input files: their stems, made unique with "-2", "-3", ... on a clash.
std::vector<std::string> object_names(const std::vector<std::filesystem::path>& paths);

//! \throw InvalidInput when `output` is the same file as one of `inputs` (never overwrite an input).
void refuse_overwriting_inputs(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs);

//! Before any work: `dir` can be the output folder — it is one, or the nearest existing folder above
//! it is a writable folder where it can be made. Nothing is created.
//! \throw IoError "<dir>: <why> (output folder)" otherwise (exit 3).
void check_output_dir(const std::filesystem::path& dir);
//! check_output_dir, then the folder made (with its parents). \throw IoError as check_output_dir.
void make_output_dir(const std::filesystem::path& dir);
//! The same for an output file: not a folder, in an existing writable folder.
void check_output_file(const std::filesystem::path& file);

//! True when stderr is a terminal (progress is shown only then).
bool stderr_is_terminal();

}  // namespace mm::cli
