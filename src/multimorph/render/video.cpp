#include "multimorph/render/video.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <tbb/parallel_for.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <sstream>
#include <thread>

#include "multimorph/blend/blend.h"
#include "multimorph/core/errors.h"
#include "multimorph/core/stopwatch.h"
#include "multimorph/io/atomic_file.h"

extern char** environ;

namespace mm {

std::string to_string(VideoFormat format) { return format == VideoFormat::gif ? "gif" : "mp4"; }

VideoFormat video_format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".mp4") return VideoFormat::mp4;
  if (ext == ".gif") return VideoFormat::gif;
  throw InvalidInput(path.string() + ": a video is .mp4 (H.264) or .gif");
}

std::vector<double> frame_times(double start, double end, double fps) {
  if (!(fps > 0.0 && fps <= 1000.0)) throw InvalidInput("frame rate must be in (0, 1000] frames per second");
  if (!std::isfinite(start) || !std::isfinite(end) || end < start) throw InvalidInput("frame times: bad time range");
  const double frames = std::round((end - start) * fps);
  if (frames >= kMaxFrames) {
    char what[160];
    std::snprintf(what, sizeof what,
                  "%g s at %g fps is %.3g frames, more than the limit of %.0f (a lower --fps or closer keys)",
                  end - start, fps, frames + 1, kMaxFrames);
    throw InvalidInput(what);
  }
  const int n = static_cast<int>(frames) + 1;
  std::vector<double> times(n, start);
  for (int f = 1; f < n; ++f) times[f] = f == n - 1 ? end : start + (end - start) * f / (n - 1);
  return times;
}

void check_video_options(VideoFormat format, int width, int height, double fps) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw InvalidInput("video size " + std::to_string(width) + "x" + std::to_string(height) +
                       " is not in 1..16384 per side");
  if (!(fps > 0.0 && fps <= 1000.0)) throw InvalidInput("frame rate must be in (0, 1000] frames per second");
  if (format == VideoFormat::mp4 && (width % 2 || height % 2)) {
    const int w = width + width % 2, h = height + height % 2;
    throw InvalidInput("video size " + std::to_string(width) + "x" + std::to_string(height) +
                       ": H.264 MP4 (yuv420p) needs an even width and height, e.g. " + std::to_string(w) + "x" +
                       std::to_string(h));
  }
  if (format == VideoFormat::gif && fps > 50.0)
    throw InvalidInput("a GIF plays at most 50 frames per second (delays are in 1/100 s), got " + std::to_string(fps));
}

std::optional<std::filesystem::path> find_program(std::string_view name) {
  if (name.empty()) return std::nullopt;
  auto executable = [](const std::filesystem::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string_view::npos) {
    if (executable(std::filesystem::path(name))) return std::filesystem::path(name);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path p = std::filesystem::path(dir.empty() ? "." : dir) / std::string(name);
    if (executable(p)) return p;
  }
  return std::nullopt;
}

std::filesystem::path require_ffmpeg(const std::string& program) {
  if (auto p = find_program(program)) return *p;
  throw IoError(program + " not found: videos need ffmpeg (apt-get install ffmpeg; scripts/setup.sh installs it)");
}

// ---------------------------------------------------------------------------------------------

namespace {

std::string fps_text(double fps) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", fps);
  return buf;
}

// The last non-empty line of a file (ffmpeg's error), at most 300 characters.
std::string last_line(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  if (last.size() > 300) last = last.substr(0, 300) + "...";
  return last;
}

// Writes all bytes to a pipe with SIGPIPE blocked in this thread; false when the reader is gone.
bool write_to_pipe(int fd, const std::uint8_t* data, std::size_t size) {
  sigset_t pipe_signal, old;
  sigemptyset(&pipe_signal);
  sigaddset(&pipe_signal, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_signal, &old);
  bool ok = true;
  while (size > 0) {
    const ssize_t done = ::write(fd, data, size);
    if (done < 0 && errno == EINTR) continue;
    if (done < 0) {
      ok = false;
      break;
    }
    data += done;
    size -= static_cast<std::size_t>(done);
  }
  if (!ok && errno == EPIPE) {  // the SIGPIPE this write raised is pending for this thread: take it
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_signal, nullptr, &zero) == SIGPIPE) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

struct VideoWriter::Process {
  std::unique_ptr<AtomicFile> output;  // the temporary file ffmpeg writes, renamed by commit()
  std::filesystem::path log;           // ffmpeg's stderr
  pid_t pid = -1;
  int pipe = -1;   // ffmpeg's stdin
  int status = 0;  // waitpid status once waited

  // Closes the pipe and waits for ffmpeg; returns its exit code (128 + signal when killed).
  int wait() {
    if (pipe >= 0) ::close(pipe);
    pipe = -1;
    if (pid > 0) {
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      pid = -1;
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  }
  ~Process() {
    if (pid > 0) ::kill(pid, SIGTERM);
    wait();
    if (!log.empty()) ::unlink(log.c_str());
  }
};

VideoWriter::VideoWriter(const std::filesystem::path& path, const VideoEncoderOptions& o) : path_(path), options_(o) {
  check_video_options(o.format, o.width, o.height, o.fps);
  if (o.crf < 0 || o.crf > 51) throw InvalidInput("crf must be in 0..51");
  const std::filesystem::path program = require_ffmpeg(o.ffmpeg);

  process_ = std::make_unique<Process>();
  Process& p = *process_;
  p.output = std::make_unique<AtomicFile>(path);
  {
    std::string log = (std::filesystem::temp_directory_path() / "multimorph-ffmpeg-XXXXXX").string();
    const int fd = ::mkstemp(log.data());
    if (fd < 0) throw IoError(path.string() + ": cannot create a log file for ffmpeg: " + std::strerror(errno));
    ::close(fd);
    p.log = log;
  }
  const std::string size = std::to_string(o.width) + "x" + std::to_string(o.height);
  std::vector<std::string> args = {program.string(), "-hide_banner", "-loglevel", "error", "-y", "-f",
                                   "rawvideo",       "-pix_fmt",     "rgb24",     "-s",    size, "-r",
                                   fps_text(o.fps),  "-i",           "pipe:0",    "-an"};
  if (o.format == VideoFormat::mp4) {
    for (const char* a : {"-c:v", "libx264", "-preset", "medium", "-crf"}) args.push_back(a);
    args.push_back(std::to_string(o.crf));
    for (const char* a : {"-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"}) args.push_back(a);
  } else {
    for (const char* a : {"-vf", "split[a][b];[a]palettegen[p];[b][p]paletteuse", "-loop", "0", "-f", "gif"})
      args.push_back(a);
  }
  args.push_back(p.output->temporary().string());

  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw IoError(path.string() + ": cannot create a pipe: " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, p.log.c_str(), O_WRONLY | O_TRUNC, 0);
  // The child starts with default signal dispositions and an empty mask, whatever this process has.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, all;
  sigemptyset(&none);
  sigfillset(&all);
  sigdelset(&all, SIGKILL);
  sigdelset(&all, SIGSTOP);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int err = ::posix_spawn(&p.pid, argv[0], &actions, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  ::close(fds[0]);
  if (err != 0) {
    ::close(fds[1]);
    p.pid = -1;
    throw IoError(path.string() + ": cannot start " + program.string() + ": " + std::strerror(err));
  }
  p.pipe = fds[1];
}

VideoWriter::~VideoWriter() = default;  // Process and AtomicFile clean up

void VideoWriter::fail_stopped() {
  const int code = process_->wait();
  std::string why = last_line(process_->log);
  process_.reset();  // removes the temporary file
  throw IoError(path_.string() + ": ffmpeg failed (exit " + std::to_string(code) + ")" +
                (why.empty() ? "" : ": " + why));
}

void VideoWriter::write(const Image& frame) {
  if (!process_ || process_->pipe < 0) throw IoError(path_.string() + ": frame written after finish or failure");
  if (frame.width != options_.width || frame.height != options_.height)
    throw InvalidInput("video frame " + std::to_string(frame.width) + "x" + std::to_string(frame.height) +
                       " in a video of " + std::to_string(options_.width) + "x" + std::to_string(options_.height));
  if (!write_to_pipe(process_->pipe, frame.pixels.data(), frame.pixels.size())) fail_stopped();
  ++frames_;
}

void VideoWriter::finish() {
  if (!process_ || process_->pipe < 0) throw IoError(path_.string() + ": finish after finish or failure");
  if (frames_ == 0) throw InvalidInput(path_.string() + ": a video needs at least one frame");
  ::close(process_->pipe);
  process_->pipe = -1;
  if (process_->wait() != 0) fail_stopped();
  process_->output->commit();
  process_.reset();
}

// ---------------------------------------------------------------------------------------------

VideoReport write_animation_video(const std::filesystem::path& path, const CompatibleSet& set,
                                  const Animation& animation, const AnimationVideoOptions& o) {
  const VideoFormat format = video_format_of(path);
  check_video_options(format, o.render.width, o.render.height, o.fps);
  (void)fit_camera({}, o.render);  // option errors before any work
  if (animation.object_count() != set.num_objects())
    throw InvalidInput("the animation has " + std::to_string(animation.object_count()) + " objects, the set " +
                       std::to_string(set.num_objects()));
  const std::vector<double> times = frame_times(animation.start_time(), animation.end_time(), o.fps);
  const int n = static_cast<int>(times.size());
  const BlendOptions bo = animation.blend_options();
  VideoReport report;
  report.frames = n;
  report.duration = n / o.fps;
  Stopwatch watch;

  const PreparedBlend prepared(set, bo);  // a rigid blend's factorization, once for all frames
  auto positions_at = [&](double t) { return prepared.positions(animation.evaluate(t)); };

  // One camera for all frames: the box of every frame's blend (blending is cheap next to rendering).
  RenderOptions ro = o.render;
  if (!ro.frame) {
    std::vector<BoundingBox> boxes(n);
    tbb::parallel_for(0, n, [&](int f) {
      const std::vector<Vec3> p = positions_at(times[f]);
      boxes[f] = bounding_box(TriMesh{p, {}});
    });
    BoundingBox box = boxes[0];
    for (const BoundingBox& b : boxes) box = union_box(box, b);
    ro.frame = box;
  }
  report.box_seconds = watch.lap();

  VideoWriter video(
      path, {.format = format, .width = ro.width, .height = ro.height, .fps = o.fps, .crf = o.crf, .ffmpeg = o.ffmpeg});
  const int batch = o.batch > 0 ? o.batch : 2 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::vector<Image> frames(std::min(batch, n));
  for (int first = 0; first < n; first += batch) {
    const int count = std::min(batch, n - first);
    tbb::parallel_for(0, count, [&](int i) {
      const TriMesh mesh{positions_at(times[first + i]), set.triangles};
      frames[i] = MeshRenderer(mesh, nullptr, ro.crease_angle_deg).render(ro);
    });
    report.render_seconds += watch.lap();
    for (int i = 0; i < count; ++i) {
      video.write(frames[i]);
      report_progress(o.progress, "video frames", static_cast<double>(first + i + 1) / n);
    }
    report.ffmpeg_seconds += watch.lap();
  }
  video.finish();
  report.ffmpeg_seconds += watch.lap();
  return report;
}

}  // namespace mm
