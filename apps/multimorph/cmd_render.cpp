// multimorph render IN... -o OUT.png [--size WxH] [--view AZ,EL] [--wireframe] [--color C]
//   [--background C] [--overlay MESH] [--frame-box X0,Y0,Z0,X1,Y1,Z1] [WEIGHTS as blend]
//   [--sheet polygon|pairs --grid K] [--timings]
#include <cstdio>

#include "cli.h"
#include "image_options.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/weights.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/io/atomic_file.h"
#include "multimorph/render/contact_sheet.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"
#include "set_input.h"

namespace mm::cli {
namespace {

namespace fs = std::filesystem;

// Renders `mesh` (and the overlay) and writes the PNG; with `timings`, one line of stage seconds.
Image render_and_write(const TriMesh& mesh, const TriMesh* overlay, const RenderOptions& ro, const std::string& output,
                       bool timings, const char* first_stage, double first_seconds) {
  Stopwatch watch;
  const MeshRenderer renderer(mesh, overlay, ro.crease_angle_deg);
  watch.lap();
  const Image image = renderer.render(ro);
  const double render_seconds = watch.lap();
  const std::string bytes = encode_image(image, image_format_of(output));
  const double encode_seconds = watch.lap();
  write_file_atomically(output, bytes);
  if (timings) {
    std::printf("stages: %s %.3f s", first_stage, first_seconds);
    for (const auto& [stage, s] : renderer.stage_seconds()) std::printf(", %s %.3f s", stage.c_str(), s);
    std::printf(", rays and shading %.3f s, encoding %.3f s, writing %.3f s\n", render_seconds, encode_seconds,
                watch.lap());
  }
  return image;
}

}  // namespace

void add_render_command(CLI::App& app, int& result) {
  struct Options {
    std::vector<std::string> inputs;
    std::string output, overlay, overlay_color;
    ImageArgs image;
    WeightArgs weights;
    std::string sheet;
    std::string frame, frame_box;
    int grid = 5;
    bool no_labels = false;
    bool timings = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("render", "Render a mesh, a blend of a set, or a contact sheet of a set to PNG (headless)");
  cmd->add_option("inputs", opt->inputs, "A mesh file, or a set (.glb from 'compat', or compatible mesh files)")
      ->required();
  cmd->add_option("-o,--output", opt->output, "Output image: .png, or .jpg/.jpeg")->required();
  add_image_options(*cmd, opt->image, "Image size WxH (default 800x600; a sheet's tile, default 256x256)");
  cmd->add_option("--overlay", opt->overlay,
                  "A second mesh drawn in another colour (e.g. the original over its remesh)");
  cmd->add_option("--overlay-color", opt->overlay_color, "Overlay colour R,G,B or #rrggbb");
  const std::vector<CLI::Option*> weight_choices = add_weight_options(*cmd, opt->weights);
  auto* s = cmd->add_option("--sheet", opt->sheet,
                            "Contact sheet of a set: polygon (the n-gon space) or pairs (a row per pair)")
                ->check(CLI::IsMember({"polygon", "pairs"}));
  cmd->add_option("--grid", opt->grid, "Sheet: polygon K x K cells, pairs K steps")->capture_default_str();
  cmd->add_flag("--no-labels", opt->no_labels, "Sheet: no weights printed on the tiles");
  cmd->add_option("--frame", opt->frame,
                  "Sheet: auto (the default: common, or each where the objects' sizes differ more than 3x), common "
                  "(one frame for every tile: sizes compare) or each (every tile framed to its own shape)")
      ->check(CLI::IsMember({"auto", "common", "each"}))
      ->needs(s);
  cmd->add_option("--frame-box", opt->frame_box,
                  "Frame this box MIN_X,MIN_Y,MIN_Z,MAX_X,MAX_Y,MAX_Z instead of the shape's own bounding box "
                  "(pictures of different shapes at one scale)")
      ->excludes(s);
  cmd->add_flag("--timings", opt->timings, "Print the seconds of each stage (read, normals, BVH, rays, PNG)");
  for (auto* w : weight_choices) s->excludes(w);

  cmd->callback([opt, &result] {
    std::vector<fs::path> inputs(opt->inputs.begin(), opt->inputs.end());
    if (!opt->overlay.empty()) inputs.push_back(opt->overlay);
    for (const fs::path& f : opt->weights.files()) inputs.push_back(f);
    refuse_overwriting_inputs(opt->output, inputs);
    check_output_file(opt->output);
    (void)image_format_of(opt->output);  // .png or .jpg, before any work
    const bool sheet = !opt->sheet.empty();
    RenderOptions ro = sheet ? render_options(opt->image, 256, 256) : render_options(opt->image, 800, 600);
    if (!opt->overlay_color.empty()) ro.overlay_color = parse_color(opt->overlay_color);
    if (!opt->frame_box.empty()) {
      const std::vector<double> b = parse_point(opt->frame_box, 6, "--frame-box");
      ro.frame = BoundingBox{.min = Vec3(b[0], b[1], b[2]), .max = Vec3(b[3], b[4], b[5])};
      if (!(ro.frame->min.array() <= ro.frame->max.array()).all() || !(ro.frame->diagonal() > 0))
        throw InvalidInput("--frame-box: '" + opt->frame_box + "' is not a box (MIN_X,MIN_Y,MIN_Z,MAX_X,MAX_Y,MAX_Z)");
    }

    const bool is_set = opt->inputs.size() > 1 || is_set_file(opt->inputs[0]);
    if (!is_set && (opt->weights.given() || sheet || !opt->weights.masks.empty()))
      throw InvalidInput("weights, masks and --sheet need a set (a .glb or several compatible meshes)");
    if (sheet && !opt->overlay.empty()) throw InvalidInput("--overlay does not apply to a sheet");

    Stopwatch watch;
    if (!is_set) {
      const TriMesh mesh = load_mesh(opt->inputs[0]);
      TriMesh overlay;
      if (!opt->overlay.empty()) overlay = load_mesh(opt->overlay);
      const double read_seconds = watch.lap();
      const Image image = render_and_write(mesh, opt->overlay.empty() ? nullptr : &overlay, ro, opt->output,
                                           opt->timings, "read", read_seconds);
      std::printf("wrote %s (%dx%d, %d faces%s)\n", opt->output.c_str(), image.width, image.height, mesh.num_faces(),
                  opt->overlay.empty() ? "" : (", overlay " + std::to_string(overlay.num_faces()) + " faces").c_str());
      result = kOk;
      return;
    }

    const CompatibleSet set = load_set(opt->inputs);
    const BlendOptions bo = blend_options(opt->weights, set);
    if (sheet) {
      SheetOptions so{.tile = ro, .grid = opt->grid, .blend = bo, .labels = !opt->no_labels};
      if (opt->frame == "each") so.frame = SheetFrame::each;
      if (opt->frame == "common") so.frame = SheetFrame::common;
      if (opt->frame.empty() && sheet_frame(set, so.frame) == SheetFrame::each)
        std::printf(
            "frame: each tile on its own shape (the objects' sizes differ more than %gx; --frame common "
            "shows them at one scale)\n",
            kSizeRatioWarning);
      if (!opt->weights.coords.empty()) {
        if (opt->sheet != "polygon")
          throw InvalidInput("--coords applies to --polygon, --polyhedron and --sheet polygon");
        so.coordinates = parse_polygon_coordinates(opt->weights.coords);
      }
      if (opt->weights.clamp) throw InvalidInput("--clamp does not apply to a sheet");
      const Image image = opt->sheet == "polygon" ? polygon_sheet(set, so) : pairs_sheet(set, so);
      write_image(opt->output, image);
      std::printf("wrote %s (%s sheet of %d objects, %dx%d)\n", opt->output.c_str(), opt->sheet.c_str(),
                  set.num_objects(), image.width, image.height);
      result = kOk;
      return;
    }
    const std::vector<double> weights = resolve_weights(opt->weights, set, bo, true);
    TriMesh overlay;
    if (!opt->overlay.empty()) overlay = load_mesh(opt->overlay);
    const TriMesh mesh = blend(set, weights, bo);
    const double read_seconds = watch.lap();
    print_weights(opt->weights, set, bo, weights);
    const Image image = render_and_write(mesh, opt->overlay.empty() ? nullptr : &overlay, ro, opt->output, opt->timings,
                                         "read and blend", read_seconds);
    std::printf("wrote %s (%dx%d, %d faces)\n", opt->output.c_str(), image.width, image.height, mesh.num_faces());
    result = kOk;
  });
}

}  // namespace mm::cli
