// multimorph: multimorphing of closed triangle meshes, from the command line.
#include <iostream>

#include "cli.h"
#include "multimorph/core/errors.h"

#ifndef MM_VERSION
#define MM_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace mm::cli;
  CLI::App app{"multimorph " MM_VERSION " - morph closed triangle meshes with different connectivity", "multimorph"};
  app.set_version_flag("--version", "multimorph " MM_VERSION);
  app.require_subcommand(1);
  app.failure_message(CLI::FailureMessage::help);

  int result = kOk;
  add_info_command(app, result);
  add_shapes_command(app, result);
  add_param_command(app, result);
  add_compat_command(app, result);
  add_distance_command(app, result);
  add_blend_command(app, result);
  add_animate_command(app, result);
  add_render_command(app, result);
  add_demo_command(app, result);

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
