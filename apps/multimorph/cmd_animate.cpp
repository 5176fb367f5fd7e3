// multimorph animate SET.glb --keys FILE [--fps 30] [--mode M] [--method linear|rigid] [--interpolation I]
//   [--base NAME] [--inbetween NAME=TARGET@W ...] [--inbetween-path linear|smooth]
//   [-o anim.glb [--bake K]] [--frames DIR [--format obj|ply]] [--video OUT.mp4] [--gif OUT.gif]
//   [--size WxH] [--view AZ,EL] [--save-settings FILE]
#include <algorithm>
#include <cstdio>

#include "cli.h"
#include "image_options.h"
#include "multimorph/anim/bake.h"
#include "multimorph/anim/keyframes.h"
#include "multimorph/anim/settings.h"
#include "multimorph/blend/blend.h"
#include "multimorph/blend/weight_source.h"
#include "multimorph/core/errors.h"
#include "multimorph/io/anim_gltf.h"
#include "multimorph/io/set_gltf.h"
#include "multimorph/io/settings_file.h"
#include "multimorph/io/write_mesh.h"
#include "multimorph/render/video.h"
#include "progress_bar.h"
#include "set_input.h"

namespace mm::cli {

void add_animate_command(CLI::App& app, int& result) {
  struct Options {
    std::string set, keys, mode, method, interpolation, base, output, frames, format = "obj", save, video, gif;
    std::vector<std::string> inbetweens;  // NAME=TARGET@W
    std::string inbetween_path;
    int bake = 0;  // 0: adaptive
    double fps = kDefaultFps;
    ImageArgs image;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("animate",
                                     "Animate a compatible set by keyframes: an animated glTF (morph targets + weight "
                                     "animation) or one mesh per frame");
  cmd->add_option("set", opt->set, "A set file (.glb from 'compat')")->required();
  cmd->add_option("--keys", opt->keys, "Settings file with the keys (.xml or .json; see README 'Animation settings')")
      ->required();
  cmd->add_option("--fps", opt->fps,
                  "Frame rate for --frames, --video and --gif, and for resampling average mode in glTF")
      ->check(CLI::Range(0.001, 1000.0))
      ->capture_default_str();
  cmd->add_option("--mode", opt->mode, "Override the settings' mode: relative, average or mean")
      ->check(CLI::IsMember({"relative", "average", "mean"}));
  cmd->add_option("--method", opt->method,
                  "Override the settings' blend method: linear or rigid (rotation-aware; -o bakes it)")
      ->check(CLI::IsMember({"linear", "rigid"}));
  cmd->add_option("--interpolation", opt->interpolation, "Override the settings' interpolation: linear, step or cubic")
      ->check(CLI::IsMember({"linear", "step", "cubic"}));
  cmd->add_option("--base", opt->base, "Override the settings' base object, by name (relative mode)");
  cmd->add_option("--inbetween", opt->inbetweens,
                  "NAME=TARGET@W: object NAME is TARGET's shape at weight W in (0, 1), added to the settings' "
                  "in-betweens (repeatable)")
      ->expected(1)
      ->take_all();
  cmd->add_option("--inbetween-path", opt->inbetween_path,
                  "Override the settings' path through the in-betweens: linear (straight segments) or smooth "
                  "(Catmull-Rom; -o bakes it)")
      ->check(CLI::IsMember({"linear", "smooth"}));
  auto* output = cmd->add_option("-o,--output", opt->output, "Animated glTF binary to write (.glb)");
  cmd->add_option("--bake", opt->bake,
                  "-o of a rigid animation or a smooth in-between path: K samples per key interval (default: as "
                  "many as keep the baked path within 0.1 % of the diagonal)")
      ->check(CLI::Range(1, 1 << 20))
      ->needs(output);
  cmd->add_option("--frames", opt->frames, "Directory for one mesh per frame (frame_0000.obj, ...)");
  cmd->add_option("--format", opt->format, "Frame format")->check(CLI::IsMember({"obj", "ply"}))->capture_default_str();
  cmd->add_option("--save-settings", opt->save, "Also write the settings used (.xml or .json: converts between them)");
  cmd->add_option("--video", opt->video, "H.264 video to write (.mp4; needs ffmpeg): the rendered animation");
  cmd->add_option("--gif", opt->gif, "Animated GIF to write (.gif; needs ffmpeg; at most 50 fps)");
  add_image_options(*cmd, opt->image, "Video frame size WxH (default 640x480; even sides for --video)");

  cmd->callback([opt, &result] {
    namespace fs = std::filesystem;
    if (opt->output.empty() && opt->frames.empty() && opt->save.empty() && opt->video.empty() && opt->gif.empty())
      throw InvalidInput(
          "nothing to write: give -o anim.glb, --frames DIR, --video OUT.mp4, --gif OUT.gif or --save-settings FILE");
    for (const std::string& out : {opt->output, opt->save, opt->video, opt->gif})
      if (!out.empty()) {
        refuse_overwriting_inputs(out, {opt->set, opt->keys});
        check_output_file(out);
      }
    if (!opt->frames.empty()) check_output_dir(opt->frames);
    // Video options are checked, and ffmpeg looked for, before any file is read.
    const RenderOptions frame_options = render_options(opt->image, 640, 480);
    std::vector<std::pair<std::string, VideoFormat>> videos;
    if (!opt->video.empty()) videos.push_back({opt->video, VideoFormat::mp4});
    if (!opt->gif.empty()) videos.push_back({opt->gif, VideoFormat::gif});
    for (const auto& [file, format] : videos) {
      if (video_format_of(file) != format)
        throw InvalidInput(std::string(format == VideoFormat::mp4 ? "--video" : "--gif") + " writes a ." +
                           to_string(format) + " file, got '" + file + "'");
      check_video_options(format, frame_options.width, frame_options.height, opt->fps);
    }
    if (!videos.empty()) (void)require_ffmpeg();
    if (!opt->output.empty()) {
      std::string ext = fs::path(opt->output).extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (ext != ".glb") throw InvalidInput("-o: the animated file is a glTF binary (.glb), got '" + opt->output + "'");
    }

    const CompatibleSet set = read_set_glb(opt->set);
    Animation anim = read_settings(opt->keys);
    check_applies_to(anim, set);
    if (!opt->mode.empty()) anim.set_mode(parse_blend_mode(opt->mode));
    if (!opt->method.empty()) anim.set_method(parse_blend_method(opt->method));
    if (!opt->interpolation.empty()) anim.set_interpolation(parse_interpolation(opt->interpolation));
    if (!opt->base.empty()) anim.set_base(set.index_of(opt->base));
    if (!opt->inbetweens.empty()) {
      std::vector<Inbetween> all = anim.options().inbetweens;
      for (const std::string& b : opt->inbetweens) all.push_back(parse_inbetween(b, set));
      anim.set_inbetweens(std::move(all));
    }
    if (!opt->inbetween_path.empty()) anim.set_inbetween_path(parse_inbetween_path(opt->inbetween_path));
    require_playable(anim, opt->keys);
    const BlendOptions bo = anim.blend_options();
    std::printf("animation: %zu keys, %g s to %g s, %s interpolation, %s mode", anim.keys().size(), anim.start_time(),
                anim.end_time(), to_string(anim.options().interpolation).c_str(), to_string(bo.mode).c_str());
    if (bo.mode == BlendMode::relative) std::printf(" (base %s)", set.names[bo.base].c_str());
    if (bo.method == BlendMethod::rigid) std::printf(", rigid");
    if (!bo.inbetweens.empty())
      std::printf(", %zu in-betweens (%s path)", bo.inbetweens.size(), to_string(bo.inbetween_path).c_str());
    std::printf(", %d objects\n", set.num_objects());

    if (!opt->save.empty()) {
      write_settings(opt->save, anim);
      std::printf("wrote %s\n", opt->save.c_str());
    }
    if (!opt->output.empty()) {
      const GltfAnimation g = gltf_animation(set, anim, {.fps = opt->fps, .bake = {.samples_per_interval = opt->bake}});
      const WeightTrack& track = g.track;
      write_animation_glb(opt->output, g.set ? *g.set : set, track);
      const char* kind = track.interpolation == Interpolation::step    ? "STEP"
                         : track.interpolation == Interpolation::cubic ? "CUBICSPLINE"
                                                                       : "LINEAR";
      const std::string corners =
          track.inbetween_keys ? ", " + std::to_string(track.inbetween_keys) + " at in-betweens' weights" : "";
      std::string how = track.resampled ? ", resampled: average mode normalizes" : ", exact";
      if (g.bake) {
        const BakeReport& b = *g.bake;
        const char* what = bo.method == BlendMethod::rigid ? "the rigid path" : "the smooth in-between path";
        how = std::string(", baked: ") + what;
        std::printf("baked %s: %zu samples", what, b.samples);
        if (anim.options().interpolation == Interpolation::step) {
          std::printf(" at the keys (step keys: exact)\n");
        } else {
          if (b.adaptive)
            std::printf(" chosen to stay within %g %% of the diagonal", 100 * b.tolerance);
          else
            std::printf(" (%d per key interval)", opt->bake);
          if (b.capped) std::printf(" (stopped at the cap of %zu samples short of it)", BakeOptions{}.max_samples);
          std::printf("; at most %.4f %% of the diagonal from it (checked at %zu times, worst at t = %g s)\n",
                      100 * b.distance, b.checked, b.distance_time);
        }
      }
      std::printf("wrote %s (%d vertices, %d morph targets, glTF %s sampler, %zu samples%s%s)\n", opt->output.c_str(),
                  set.num_vertices(), track.objects - 1, kind, track.times.size(), corners.c_str(), how.c_str());
    }
    if (!opt->frames.empty()) {
      const fs::path dir = opt->frames;
      const std::vector<double> times = frame_times(anim.start_time(), anim.end_time(), opt->fps);
      make_output_dir(dir);
      const int count = static_cast<int>(times.size());
      const int digits = std::max(4, static_cast<int>(std::to_string(count - 1).size()));
      const PreparedBlend prepared(set, bo);
      for (int f = 0; f < count; ++f) {
        std::string name = std::to_string(f);
        name = "frame_" + std::string(digits - name.size(), '0') + name + "." + opt->format;
        write_mesh(dir / name, prepared.mesh(anim.evaluate(times[f])));
      }
      std::printf("wrote %d frames (%s) to %s at %g fps\n", count, opt->format.c_str(), opt->frames.c_str(), opt->fps);
    }
    for (const auto& [file, format] : videos) {
      ProgressBar bar;
      const VideoReport r = write_animation_video(
          file, set, anim, {.render = frame_options, .fps = opt->fps, .progress = bar.callback()});
      std::printf("wrote %s (%d frames, %dx%d, %g fps, %.2f s; render %.2f s, waiting for ffmpeg %.2f s)\n",
                  file.c_str(), r.frames, frame_options.width, frame_options.height, opt->fps, r.duration,
                  r.box_seconds + r.render_seconds, r.ffmpeg_seconds);
    }
    result = kOk;
  });
}

}  // namespace mm::cli
