// multimorph view SET.glb | MESH... [--port P]
// Serves the browser viewer (web/, embedded at build time) and the set on 127.0.0.1 until
// SIGINT or SIGTERM; prints the URL and opens no browser.
#include <pthread.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli.h"
#include "set_input.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/set_gltf.h"
#include "view/http_server.h"
#include "view/web_assets.h"

namespace mm::cli {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in || in.bad()) throw IoError(path.string() + ": cannot read the file");
  return s.str();
}

// The set as the page loads it: a .glb set as given (after checking that it reads as one),
// anything else (a .gltf set, compatible meshes) written as set.glb.
std::string set_glb_bytes(const std::vector<std::string>& inputs) {
  CompatibleSet set;
  try {
    set = load_set(inputs);
  } catch (const TopologyError& e) {
    throw TopologyError(std::string(e.what()) + " (make a set first with 'multimorph compat')");
  }
  std::string extension = fs::path(inputs[0]).extension().string();
  std::ranges::transform(extension, extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (inputs.size() == 1 && extension == ".glb") return read_bytes(inputs[0]);
  const fs::path tmp = fs::temp_directory_path() / ("multimorph-view-" + std::to_string(::getpid()) + ".glb");
  write_set_glb(tmp, set);
  std::string bytes = read_bytes(tmp);
  fs::remove(tmp);
  return bytes;
}

}  // namespace

void add_view_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    int port = 0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("view", "Show a compatible set in the browser: serves the viewer page on 127.0.0.1");
  cmd->add_option("inputs", opt->inputs, "A set file (.glb from 'compat') or compatible mesh files (one connectivity)")->required();
  cmd->add_option("--port", opt->port, "TCP port (0: a free one)")->check(CLI::Range(0, 65535))->capture_default_str();

  cmd->callback([opt, &result] {
    // SIGINT/SIGTERM are taken by a thread of their own (sigwait), blocked in every other
    // thread (TBB's workers included, hence first), so stopping never runs in a signal handler.
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

    std::map<std::string, view::Resource> resources;
    for (const view::WebAsset& a : view::web_assets())
      resources[std::string(a.path)] = {std::string(a.content_type), std::string(a.bytes)};
    resources["/set.glb"] = {"model/gltf-binary", set_glb_bytes(opt->inputs)};

    view::ViewServer server(std::move(resources), {.port = opt->port});
    std::printf("multimorph view: serving on %s (Ctrl+C stops)\n", server.url().c_str());
    std::fflush(stdout);
    std::atomic<bool> finished = false;
    std::thread stopper([&] {
      int signal = 0;
      sigwait(&stop_signals, &signal);
      // A signal may come before run() listens, when stop() does nothing yet: repeat.
      while (!finished) {
        server.stop();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
    const auto join_stopper = [&] {
      finished = true;
      pthread_kill(stopper.native_handle(), SIGTERM);  // wakes its sigwait when no signal came
      stopper.join();
    };
    try {
      server.run();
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
