// Tests of render/video.h: frame times, format rules, and ffmpeg as a child process (a real one
// where installed, and fake ones that fail) — never a half-written output.
#include "multimorph/render/video.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_runner.h"
#include "ffmpeg_tools.h"
#include "multimorph/core/errors.h"
#include "test_meshes.h"
#include "scratch_dir.h"

namespace fs = std::filesystem;

namespace mm {
namespace {

using test::fake_ffmpeg;
using test::probed_frames;

fs::path scratch(const std::string& name) {
  const fs::path dir = mm::test::scratch_root("video") / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Files in `dir` other than the fake ffmpeg: a failed run must leave none (no temporary either).
int leftovers(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename() != "ffmpeg";
  return n;
}

Image frame(int w, int h, std::uint8_t shade) { return Image(w, h, {shade, shade, shade}); }

TEST(FrameTimes, EndOnTheLastKeyWithTheRoundedCount) {
  auto t = frame_times(0.0, 2.0, 30.0);
  ASSERT_EQ(t.size(), 61u);
  for (size_t f = 0; f < t.size(); ++f) EXPECT_NEAR(t[f], f / 30.0, 1e-12);
  EXPECT_EQ(t.back(), 2.0);
  t = frame_times(0.5, 1.52, 10.0);  // 10.2 frames: 10 intervals, the last frame on the last key
  ASSERT_EQ(t.size(), 11u);
  EXPECT_EQ(t.front(), 0.5);
  EXPECT_EQ(t.back(), 1.52);
  for (size_t f = 1; f < t.size(); ++f) EXPECT_NEAR(t[f] - t[f - 1], 0.102, 1e-12);
  EXPECT_EQ(frame_times(0.0, 1.06, 10.0).size(), 12u);  // 10.6 rounds up
  EXPECT_EQ(frame_times(3.0, 3.0, 30.0).size(), 1u);
  EXPECT_THROW((void)frame_times(0.0, 1.0, 0.0), InvalidInput);
  EXPECT_THROW((void)frame_times(1.0, 0.0, 30.0), InvalidInput);
}

TEST(Video, FormatRules) {
  EXPECT_EQ(video_format_of("a/b.MP4"), VideoFormat::mp4);
  EXPECT_EQ(video_format_of("b.gif"), VideoFormat::gif);
  EXPECT_THROW((void)video_format_of("b.avi"), InvalidInput);
  EXPECT_NO_THROW(check_video_options(VideoFormat::mp4, 480, 360, 30));
  EXPECT_THROW(check_video_options(VideoFormat::mp4, 481, 360, 30), InvalidInput);
  EXPECT_THROW(check_video_options(VideoFormat::mp4, 480, 361, 30), InvalidInput);
  EXPECT_NO_THROW(check_video_options(VideoFormat::gif, 481, 361, 30));
  EXPECT_THROW(check_video_options(VideoFormat::gif, 480, 360, 60), InvalidInput);
  try {
    check_video_options(VideoFormat::mp4, 481, 361, 30);
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("482x362"), std::string::npos) << e.what();
  }
}

TEST(Video, FindsProgramsInPath) {
  EXPECT_TRUE(find_program("sh").has_value());
  EXPECT_FALSE(find_program("no-such-program-multimorph").has_value());
  EXPECT_FALSE(find_program("/no/such/dir/ffmpeg").has_value());
}

TEST(Video, MissingFfmpegSaysToInstallIt) {
  const fs::path dir = scratch("missing");
  try {
    VideoWriter v(dir / "a.mp4", {.ffmpeg = (dir / "nothing-here").string()});
    FAIL() << "no exception";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("install"), std::string::npos) << e.what();
  }
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(Video, FfmpegThatFailsEarlyLeavesNoFile) {
  const fs::path dir = scratch("fails_early");
  // Writes a partial file to its output argument and exits without reading its input.
  const fs::path ff = fake_ffmpeg(dir, "for a; do last=$a; done; printf partial > \"$last\"; "
                                       "echo 'fake: encoder exploded' >&2; exit 7");
  VideoWriter v(dir / "a.mp4", {.width = 64, .height = 48, .ffmpeg = ff.string()});
  try {
    for (int i = 0; i < 200; ++i) v.write(frame(64, 48, 100));  // far more than a pipe holds
    v.finish();
    FAIL() << "no exception";
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ffmpeg failed (exit 7)"), std::string::npos) << what;
    EXPECT_NE(what.find("encoder exploded"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(dir / "a.mp4"));
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(Video, FfmpegThatFailsAtTheEndKeepsTheOldOutput) {
  const fs::path dir = scratch("fails_late");
  std::ofstream(dir / "a.mp4") << "old";
  const fs::path ff = fake_ffmpeg(dir, "cat > /dev/null; echo 'fake: muxer failed' >&2; exit 1");
  VideoWriter v(dir / "a.mp4", {.width = 64, .height = 48, .ffmpeg = ff.string()});
  for (int i = 0; i < 5; ++i) v.write(frame(64, 48, 100));
  EXPECT_THROW(v.finish(), IoError);
  EXPECT_EQ(test::slurp(dir / "a.mp4"), "old");
  EXPECT_EQ(leftovers(dir), 1);  // a.mp4 only
}

TEST(Video, AbandonedWriterRemovesItsTemporaryFile) {
  const fs::path dir = scratch("abandoned");
  const fs::path ff = fake_ffmpeg(dir, "cat > /dev/null");
  {
    VideoWriter v(dir / "a.mp4", {.width = 64, .height = 48, .ffmpeg = ff.string()});
    v.write(frame(64, 48, 1));
    EXPECT_THROW(v.write(frame(32, 48, 1)), InvalidInput);
  }
  EXPECT_EQ(leftovers(dir), 0);
}

TEST(Video, RealFfmpegWritesEveryFrame) {
  if (!find_program("ffmpeg") || !find_program("ffprobe")) GTEST_SKIP() << "ffmpeg not installed (scripts/setup.sh)";
  const fs::path dir = scratch("real");
  for (const char* name : {"a.mp4", "a.gif"}) {
    VideoWriter v(dir / name, {.format = video_format_of(name), .width = 64, .height = 48, .fps = 10});
    for (int i = 0; i < 17; ++i) v.write(frame(64, 48, static_cast<std::uint8_t>(10 * i)));
    v.finish();
    EXPECT_EQ(v.frames_written(), 17);
    EXPECT_EQ(probed_frames(dir / name), 17) << name;
  }
  EXPECT_EQ(leftovers(dir), 2);
}

TEST(Video, AnimationVideoHasOneFramePerFrameTime) {
  if (!find_program("ffmpeg") || !find_program("ffprobe")) GTEST_SKIP() << "ffmpeg not installed (scripts/setup.sh)";
  const fs::path dir = scratch("animation");
  const TriMesh base = test::icosphere(2);
  std::vector<TriMesh> meshes(2, base);
  for (Vec3& p : meshes[1].positions) p.x() *= 3.0;  // grows far beyond the base's box
  const CompatibleSet set = make_compatible_set(meshes, {"round", "long"});
  Animation anim(2);
  anim.add_key(0.0, std::vector<double>{1, 0});
  anim.add_key(1.2, std::vector<double>{0, 1});
  const VideoReport r = write_animation_video(dir / "a.mp4", set, anim,
                                              {.render = {.width = 96, .height = 64}, .fps = 10, .batch = 3});
  EXPECT_EQ(r.frames, 13);
  EXPECT_EQ(probed_frames(dir / "a.mp4"), 13);
  EXPECT_THROW((void)write_animation_video(dir / "b.mp4", set, anim, {.render = {.width = 95, .height = 64}}), InvalidInput);
  EXPECT_FALSE(fs::exists(dir / "b.mp4"));
}

}  // namespace
}  // namespace mm
