// multimorph view SET.glb | MESH... [--port P] [--blend-method linear|rigid] [--inbetween NAME=TARGET@W ...]
//   [--inbetween-path linear|smooth] [the options of compat_options.h]
// Serves the browser viewer (web/, embedded at build time), the set, the settings the page starts
// with (/settings.json) and the API of view/view_api.h on 127.0.0.1 until SIGINT or SIGTERM;
// prints the URL and opens no browser.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <thread>

#include "cli.h"
#include "compat_options.h"
#include "multimorph/anim/settings.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/write_mesh.h"
#include "set_input.h"
#include "view/http_server.h"
#include "view/view_api.h"
#include "view/web_assets.h"

namespace mm::cli {
namespace {

namespace fs = std::filesystem;

int stop_pipe[2] = {-1, -1};  // the stop signals' handler writes to [1], the stopper reads [0]

// What the server serves: set.glb, the set as read back from it (what `blend` and `animate`
// read from that file), and originals.glb when view made the set itself.
struct Served {
  std::string set_glb;
  std::shared_ptr<const CompatibleSet> set;
  std::string originals_glb;  //!< empty when the inputs were a set
};

// `set` served as set.glb: encoded, or `given_glb`, the bytes of the .glb file it was read from.
Served serve_set(CompatibleSet set, std::string given_glb = {}) {
  Served served;
  if (!given_glb.empty()) {
    served.set_glb = std::move(given_glb);
  } else {
    served.set_glb = encode_set_glb(set);
    set = decode_set_glb(served.set_glb, "set.glb");  // float32, as the served file holds it
  }
  served.set = std::make_shared<const CompatibleSet>(std::move(set));
  return served;
}

// A .glb set as given (after checking that it reads as one); a .gltf set or compatible meshes
// written as set.glb; plain meshes made compatible first as `compat` makes them (always when a
// compat option is given, else when they do not share one connectivity). The path options are
// checked against the names the set will have before compat runs (it can take minutes).
Served prepare(const std::vector<std::string>& inputs, const CompatArgs& compat, bool compat_given,
               const WeightArgs& paths_options) {
  if (inputs.size() == 1 && is_set_file(inputs[0])) {
    std::string extension = fs::path(inputs[0]).extension().string();
    std::ranges::transform(extension, extension.begin(), [](unsigned char c) { return std::tolower(c); });
    if (compat_given)
      throw InvalidInput(inputs[0] + ": a set file is already compatible; the compat options apply to meshes");
    std::string bytes;
    CompatibleSet set = read_set_glb(inputs[0], extension == ".glb" ? &bytes : nullptr);  // one read
    return serve_set(std::move(set), std::move(bytes));
  }
  if (!compat_given) {
    try {  // quiet: meshes that are not compatible are read again by compat, with its notes
      return serve_set(load_set(inputs, /*quiet=*/inputs.size() > 1));
    } catch (const TopologyError&) {
      if (inputs.size() < 2) throw;  // one mesh is a set of one; compat needs two
    }
  }
  if (inputs.size() < 2) throw InvalidInput("the compat options need two or more meshes to make compatible");
  const std::vector<fs::path> paths(inputs.begin(), inputs.end());
  CompatibleSet names_only;  // what blend_options reads of a set: its names and its size
  names_only.names = object_names(paths);
  names_only.shapes.resize(names_only.names.size());
  (void)blend_options(paths_options, names_only);
  CompatRun run = run_compat(compat, paths);
  print_compat_report(run.set, run.report, !compat.no_measure);
  std::string originals = encode_meshes_glb(run.inputs, run.set.names);
  Served served = serve_set(std::move(run.set));
  served.originals_glb = std::move(originals);
  return served;
}

// The settings the page starts with: the settings JSON (anim/settings.h) of an animation without
// keys and with the command line's method, in-betweens and path; the page reads it as it reads a
// settings file it loads.
std::string start_settings(const CompatibleSet& set, const BlendOptions& bo) {
  const Animation animation(
      set.num_objects(),
      {.base = bo.base, .method = bo.method, .inbetweens = bo.inbetweens, .inbetween_path = bo.inbetween_path});
  return format_settings(animation, SettingsFormat::json);
}

}  // namespace

void add_view_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    int port = 0;
    WeightArgs blend;  // the path options only: the page gives the weights, mode and base
    CompatArgs compat;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("view", "Show a compatible set in the browser: serves the viewer page on 127.0.0.1");
  cmd->add_option("inputs", opt->inputs,
                  "A set file (.glb from 'compat'), compatible mesh files (one connectivity), or meshes to make "
                  "compatible first (as 'compat' does, with its options)")
      ->required();
  cmd->add_option("--port", opt->port, "TCP port (0: a free one)")->check(CLI::Range(0, 65535))->capture_default_str();
  add_path_options(*cmd, opt->blend, "--blend-method");  // -m/--method is compat's (remesh, overlay)
  const std::vector<CLI::Option*> compat_options = add_compat_options(*cmd, opt->compat);

  cmd->callback([opt, compat_options, &result] {
    // SIGINT/SIGTERM may reach any thread (libraries such as OpenBLAS start threads of their own
    // before main), so their handler only writes the signal's number to a pipe; a thread of ours
    // reads it and stops the server, outside any signal handler.
    if (::pipe(stop_pipe) != 0) throw IoError("view: cannot create a pipe for the stop signals");
    struct sigaction on_stop {};
    on_stop.sa_handler = [](int signal) {
      const unsigned char number = static_cast<unsigned char>(signal);
      (void)!::write(stop_pipe[1], &number, 1);
    };
    sigemptyset(&on_stop.sa_mask);
    on_stop.sa_flags = SA_RESTART;
    sigaction(SIGINT, &on_stop, nullptr);
    sigaction(SIGTERM, &on_stop, nullptr);

    const bool compat_given = std::ranges::any_of(compat_options, [](const CLI::Option* o) { return o->count() > 0; });
    std::atomic<view::ViewServer*> serving = nullptr;
    std::atomic<bool> finished = false;
    std::thread stopper([&] {
      unsigned char signal = 0;
      while (::read(stop_pipe[0], &signal, 1) < 0 && errno == EINTR) {
      }
      if (signal == 0) return;  // woken by join_stopper: no signal came
      // A signal may come before run() listens, when stop() does nothing yet: repeat.
      while (!finished) {
        view::ViewServer* running = serving;
        if (running == nullptr) {
          // Still making the set (compat can take minutes): nothing to serve or stop cleanly yet,
          // and nothing written that would stay behind.
          std::_Exit(128 + signal);
        }
        running->stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
    const auto join_stopper = [&] {
      finished = true;
      const unsigned char none = 0;
      (void)!::write(stop_pipe[1], &none, 1);  // wakes the stopper when no signal came
      stopper.join();
    };
    std::optional<view::ViewServer> server;  // outlives the stopper, which may be calling stop()
    try {
      Served served = prepare(opt->inputs, opt->compat, compat_given, opt->blend);
      // Checked as `blend` checks them (its default base, the first object: the page's at the start).
      const BlendOptions bo = blend_options(opt->blend, *served.set);
      std::map<std::string, view::Resource> resources;
      resources["/settings.json"] = {"application/json", start_settings(*served.set, bo)};
      for (const view::WebAsset& a : view::web_assets())
        resources[std::string(a.path)] = {std::string(a.content_type), std::string(a.bytes)};
      resources["/set.glb"] = {"model/gltf-binary", std::move(served.set_glb)};
      if (!served.originals_glb.empty())
        resources["/originals.glb"] = {"model/gltf-binary", std::move(served.originals_glb)};

      server.emplace(std::move(resources), view::api_handlers(served.set), view::ServerOptions{.port = opt->port});
      serving = &*server;
      std::printf("multimorph view: serving on %s (Ctrl+C stops)\n", server->url().c_str());
      std::fflush(stdout);
      server->run();
    } catch (...) {
      join_stopper();
      throw;
    }
    join_stopper();
    std::printf("multimorph view: stopped\n");
    result = kOk;
  });
}

}  // namespace mm::cli
