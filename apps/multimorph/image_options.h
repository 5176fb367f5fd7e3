#pragma once
// Picture options shared by the commands that render (render, animate --video/--gif, demo).
#include <CLI/CLI.hpp>
#include <string>
#include <utility>

#include "multimorph/render/render.h"

namespace mm::cli {

struct ImageArgs {
  std::string size, view = "30,20", color, background, wire_color;
  bool wireframe = false;
  double crease = 30.0;
  int supersample = 0;
};

//! Registers --size, --view, --wireframe, --color, --background, --wire-color, --crease and
//! --supersample on `cmd`; `size_help` says what the size is of and its default.
void add_image_options(CLI::App& cmd, ImageArgs& args, const std::string& size_help);

//! "WxH", positive integers up to 16384. \throw InvalidInput "--size expects WxH ..." otherwise.
std::pair<int, int> parse_size(const std::string& text);

//! The render options of the arguments; the size is (width, height) where --size is not given.
//! \throw InvalidInput for a bad value (checked as render() would, before any file is read).
RenderOptions render_options(const ImageArgs& args, int width, int height);

}  // namespace mm::cli
