// multimorph: multimorphing of closed triangle meshes, from the command line.
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "cli.h"
#include "multimorph/core/errors.h"

#ifndef MM_VERSION
#define MM_VERSION "unknown"
#endif

namespace {

// The tool's time goes into large arrays, and on virtual machines the first touch of each 4 KiB
// page is slow: filling 180 MB took 0.65-0.97 s here, 0.02 s with transparent huge pages (reading
// a 110 MB set 2.4 s -> 0.26 s, exporting a 1M x 8 animation 2.5 s -> 1.6 s). glibc's malloc asks
// for huge pages only when told at startup (GLIBC_TUNABLES=glibc.malloc.hugetlb=1), so the tool
// re-executes itself once with it set. MM_NO_HUGE_PAGES=1 turns this off.
void use_huge_pages(char** argv) {
  if (std::getenv("MM_NO_HUGE_PAGES")) return;
  const char* current = std::getenv("GLIBC_TUNABLES");
  const std::string tunables = current ? current : "";
  if (tunables.find("glibc.malloc.hugetlb") != std::string::npos) return;  // set (by us or the user)
  const std::string value = (tunables.empty() ? "" : tunables + ":") + "glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);  // returns only on failure: run on without
  if (current)
    setenv("GLIBC_TUNABLES", current, 1);
  else
    unsetenv("GLIBC_TUNABLES");
}

}  // namespace

int main(int argc, char** argv) {
  use_huge_pages(argv);
  using namespace mm::cli;
  CLI::App app{"multimorph " MM_VERSION " - morph closed triangle meshes with different connectivity", "multimorph"};
  app.set_version_flag("--version", "multimorph " MM_VERSION);
  app.require_subcommand(1);
  // One line: what was wrong, and where the help is.
  app.failure_message([](const CLI::App* root, const CLI::Error& e) {
    std::string command = "multimorph";
    for (const CLI::App* sub : root->get_subcommands()) command += " " + sub->get_name();
    return "multimorph: " + std::string(e.what()) + " (" + command + " --help lists the options)\n";
  });

  int result = kOk;
  add_info_command(app, result);
  add_shapes_command(app, result);
  add_param_command(app, result);
  add_compat_command(app, result);
  add_distance_command(app, result);
  add_blend_command(app, result);
  add_animate_command(app, result);
  add_render_command(app, result);
  add_glyphs_command(app, result);
  add_demo_command(app, result);
  add_view_command(app, result);
  // Every command that reads mesh files (animate reads only sets, demo only its own files).
  for (const char* name : {"info", "param", "compat", "distance", "blend", "render", "glyphs", "view"}) {
    add_import_options(*app.get_subcommand(name));
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the parse error
    return code == 0 ? kOk : kUsage;
  } catch (...) {
    return report_exception();
  }
  return result;
}
