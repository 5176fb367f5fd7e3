#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <map>

#include "cli.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/validate.h"
#include "multimorph/io/read_mesh.h"

namespace mm::cli {

int classify_exception(std::string& message) {
  try {
    throw;
  } catch (const InvalidInput& e) {
    message = e.what();
    return kUsage;
  } catch (const IoError& e) {
    message = e.what();
    return kFileError;
  } catch (const TopologyError& e) {
    message = e.what();
    return kUnsuitable;
  } catch (const std::bad_alloc&) {
    message = "internal error: out of memory";
  } catch (const std::exception& e) {
    message = std::string("internal error: ") + e.what();
  } catch (...) {
    message = "internal error: unknown exception";
  }
  return kInternal;
}

int report_exception() {
  std::string message;
  const int code = classify_exception(message);
  std::cerr << "multimorph: " << message << "\n";
  return code;
}

namespace {

// Set while parsing by the one command that runs (a process runs one command).
ReadOptions g_read_options;

}  // namespace

void add_import_options(CLI::App& cmd) {
  cmd.add_option_function<double>(
         "--importer-memory",
         [](double gb) { g_read_options.importer_memory_bytes = static_cast<std::uint64_t>(gb * 1e9); },
         "Memory an import through Assimp (formats without a native reader) may use, in GB (default: 2000 x the "
         "file's size, 1 to 8 GB)")
      ->type_name("GB")
      ->check(CLI::Range(0.001, 1e6));
  cmd.add_option_function<double>(
         "--importer-time", [](double s) { g_read_options.importer_seconds = s; },
         "Seconds an import through Assimp may take (default: 5 per MB of the file, at least 30)")
      ->type_name("S")
      ->check(CLI::Range(0.001, 1e6));
  cmd.add_option_function<double>(
         "--weld", [](double eps) { g_read_options.weld_tolerance = eps; },
         "Weld vertices closer than EPS x the bounding-box diagonal after reading (0: coincident ones; for "
         "triangle soups)")
      ->type_name("EPS")
      ->check(CLI::Range(0.0, 1.0));
}

const ReadOptions& read_options() { return g_read_options; }

TriMesh load_mesh(const std::filesystem::path& path, bool quiet) {
  ReadInfo info;
  TriMesh mesh = read_mesh(path, &info, g_read_options);
  if (!quiet)
    for (const std::string& note : info.notes) std::cerr << path.string() << ": " << note << "\n";
  return mesh;
}

TriMesh load_morph_input(const std::filesystem::path& path) {
  TriMesh mesh = load_mesh(path);
  if (prepare_morph_input(mesh, path.string())) std::cerr << path.string() << ": faces re-oriented to point outward\n";
  return mesh;
}

std::vector<std::string> object_names(const std::vector<std::filesystem::path>& paths) {
  std::vector<std::string> stems;
  for (const auto& p : paths) stems.push_back(p.stem().string());
  return unique_names(stems);
}

void refuse_overwriting_inputs(const std::filesystem::path& output, const std::vector<std::filesystem::path>& inputs) {
  std::error_code ec;
  if (!std::filesystem::exists(output, ec)) return;
  for (const auto& in : inputs)
    if (std::filesystem::equivalent(output, in, ec))
      throw InvalidInput(output.string() + ": output is also an input; refusing to overwrite it");
}

void check_output_dir(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = dir.empty() ? fs::path(".") : dir;
  const bool exists = fs::exists(p, ec);
  if (exists && !fs::is_directory(p, ec)) throw IoError(dir.string() + ": exists and is not a folder (output folder)");
  if (!exists) {  // the nearest existing ancestor must be a folder, where the rest can be made
    fs::path above = fs::absolute(p, ec).parent_path();
    while (!above.empty() && !fs::exists(above, ec) && above != above.parent_path()) above = above.parent_path();
    if (!fs::is_directory(above, ec))
      throw IoError(dir.string() + ": cannot be made, " + above.string() + " is not a folder (output folder)");
    p = above;
  }
  if (::access(p.c_str(), W_OK | X_OK) != 0)
    throw IoError(dir.string() + ": " + std::strerror(errno) + " (output folder " + p.string() + ")");
}

void make_output_dir(const std::filesystem::path& dir) {
  check_output_dir(dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir.string() + ": cannot make the output folder (" + ec.message() + ")");
}

void check_output_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw IoError(file.string() + ": is a folder, not a file (output)");
  std::filesystem::path dir = file.parent_path();
  if (dir.empty()) dir = ".";
  if (!std::filesystem::is_directory(dir, ec))
    throw IoError(file.string() + ": its folder " + dir.string() + " does not exist (output)");
  check_output_dir(dir);  // writable
}

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace mm::cli
