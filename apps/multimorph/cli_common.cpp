#include <unistd.h>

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
  if (prepare_morph_input(mesh, path.string()))
    std::cerr << path.string() << ": faces re-oriented to point outward\n";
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

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

}  // namespace mm::cli
