#pragma once
//! Videos of an animated compatible set: frames rendered headless (render.h), a few at a time in
//! parallel, and piped in order as raw RGB into ffmpeg (an external program found in PATH), which
//! encodes H.264 in MP4 or an animated GIF. The output appears only when ffmpeg succeeded: it
//! writes a temporary file next to the output, renamed over it at the end (io/atomic_file.h).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "multimorph/anim/keyframes.h"
#include "multimorph/core/compatible_set.h"
#include "multimorph/core/progress.h"
#include "multimorph/render/image.h"
#include "multimorph/render/render.h"

namespace mm {

enum class VideoFormat {
  mp4,  //!< H.264 (libx264), yuv420p: even width and height
  gif,  //!< palette from all frames (palettegen/paletteuse), loops forever; at most 50 fps
};
[[nodiscard]] std::string to_string(VideoFormat format);  //!< "mp4", "gif"
//! From the extension (.mp4, .gif; any case). \throw InvalidInput for another one.
[[nodiscard]] VideoFormat video_format_of(const std::filesystem::path& path);

//! The frame times of an animation from `start` to `end` at `fps`: N = round((end − start)·fps) + 1
//! frames evenly spaced, the first at `start` and the last at `end` exactly. Where (end − start)·fps
//! is an integer (2 s at 30 fps: 61 frames) the spacing is exactly 1/fps; otherwise it is within
//! half a frame of it, so that the video still ends on the last key.
//! \throw InvalidInput for fps not in (0, 1000], end < start, values not finite, kMaxFrames frames
//! or more (the message says how many and what to change).
[[nodiscard]] std::vector<double> frame_times(double start, double end, double fps);
//! Frames an animation may have: 9 hours at 30 fps, and what a frame sequence's memory (a time
//! and a mesh's positions each) and a disk of meshes can hold.
inline constexpr double kMaxFrames = 1e6;

//! \throw InvalidInput when `format` cannot hold width × height frames at fps: MP4 needs even
//! sides (yuv420p halves the colour resolution); GIF at most 50 fps (its delays are 1/100 s, and
//! players slow shorter ones down); fps not in (0, 1000].
void check_video_options(VideoFormat format, int width, int height, double fps);

//! The executable `name` as execvp would find it: a path when `name` has a slash, else the first
//! match in PATH. std::nullopt when there is none.
[[nodiscard]] std::optional<std::filesystem::path> find_program(std::string_view name);

//! find_program(program). \throw IoError "<program> not found: videos need ffmpeg (apt-get install
//! ffmpeg; scripts/setup.sh installs it)" when there is none.
[[nodiscard]] std::filesystem::path require_ffmpeg(const std::string& program = "ffmpeg");

struct VideoEncoderOptions {
  VideoFormat format = VideoFormat::mp4;
  int width = 640, height = 480;
  double fps = 30.0;
  int crf = 20;                   //!< H.264 quality, 0 (lossless) .. 51; 18–23 look good
  std::string ffmpeg = "ffmpeg";  //!< the program, looked up in PATH
};

//! An ffmpeg process fed frame by frame. Frames go through a pipe; ffmpeg encodes while the caller
//! renders the next ones. SIGPIPE is blocked in the writing thread, so an ffmpeg that stops early
//! is an exception, never a signal.
class VideoWriter {
 public:
  //! Starts ffmpeg writing a temporary file next to `path`.
  //! \throw InvalidInput as check_video_options; IoError "ffmpeg not found ..." when the program
  //! is not installed, "<path>: ..." when the temporary file cannot be made or ffmpeg not started.
  VideoWriter(const std::filesystem::path& path, const VideoEncoderOptions& options);
  //! Without finish(): stops ffmpeg and removes the temporary file (the output is untouched).
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  //! \throw InvalidInput for a frame of another size; IoError "<path>: ffmpeg failed ..." when
  //! ffmpeg has stopped (its last error line quoted).
  void write(const Image& frame);
  //! Ends the input, waits for ffmpeg and renames the file into place.
  //! \throw IoError "<path>: ffmpeg failed (exit N): <its last error line>"; the output is then
  //! untouched and the temporary file removed.
  void finish();
  [[nodiscard]] int frames_written() const { return frames_; }

 private:
  [[noreturn]] void fail_stopped();
  void stop();
  struct Process;
  std::filesystem::path path_;
  VideoEncoderOptions options_;
  std::unique_ptr<Process> process_;
  int frames_ = 0;
};

struct AnimationVideoOptions {
  //! Size, view, colours of every frame. frame.frame empty: the box of the blends of all frames,
  //! so one camera serves the whole video and the object never jumps.
  RenderOptions render{.width = 640, .height = 480};
  double fps = 30.0;
  int crf = 20;
  std::string ffmpeg = "ffmpeg";
  //! Frames rendered at once, in parallel (memory: about batch × (frame + blended mesh)); 0: two
  //! per hardware thread.
  int batch = 0;
  ProgressCallback progress;
};

struct VideoReport {
  int frames = 0;
  double duration = 0;        //!< seconds of video: frames / fps
  double box_seconds = 0;     //!< blending every frame once for the camera's box
  double render_seconds = 0;  //!< blending and rendering the frames, all batches
  //! Waiting for ffmpeg: to take the frames (encoding that did not overlap rendering), then to
  //! finish after the last one.
  double ffmpeg_seconds = 0;
};

//! Renders `animation` of `set` at frame_times(start, end, fps) and encodes it into `path`
//! (format from the extension, video_format_of).
//! \pre check_applies_to(animation, set), at least two keys.
//! \throw InvalidInput as video_format_of, check_video_options, frame_times, render and blend
//! (Σw = 0 at a frame in average mode); IoError as VideoWriter.
VideoReport write_animation_video(const std::filesystem::path& path, const CompatibleSet& set,
                                  const Animation& animation, const AnimationVideoOptions& options = {});

}  // namespace mm
