#include "pathwarp/sim/video_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/temp_dir.h"

extern "C" {
#include <libavutil/log.h>
}

namespace pathwarp {
namespace {

namespace fs = std::filesystem;

class VideoWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tmp_.path();  // a fresh folder of this test's own
  }

  // files in the test folder (to check that nothing is left behind)
  size_t FileCount() const {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }

  testing::TempDir tmp_;
  fs::path dir_;
};

// a moving gradient, so that the encoder has something to encode
std::vector<unsigned char> Frame(int width, int height, int k) {
  std::vector<unsigned char> rgb(static_cast<size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      unsigned char* p = rgb.data() + 3 * (static_cast<size_t>(y) * width + x);
      p[0] = static_cast<unsigned char>((x + 4 * k) % 256);
      p[1] = static_cast<unsigned char>((y + 2 * k) % 256);
      p[2] = static_cast<unsigned char>(128);
    }
  }
  return rgb;
}

// peak signal-to-noise ratio of `b` against `a` (dB), 8-bit channels
double Psnr(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b) {
  EXPECT_EQ(a.size(), b.size());
  double sum = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    const double d = static_cast<double>(a[i]) - b[i];
    sum += d * d;
  }
  const double mse = sum / static_cast<double>(a.size());
  return mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99;
}

TEST_F(VideoWriterTest, Mp4DecodesToTheFramesWritten) {
  const std::string path = (dir_ / "clip.mp4").string();
  VideoOptions opt;
  opt.width = 320;
  opt.height = 240;
  opt.fps = 25;
  VideoWriter video(path, opt);
  EXPECT_EQ(video.codec_name(), "libx264");  // Debian's libavcodec has x264 built in
  for (int k = 0; k < 40; ++k) video.AddFrame(Frame(opt.width, opt.height, k));
  EXPECT_FALSE(fs::exists(path)) << "visible before Close";
  video.Close();
  ASSERT_TRUE(fs::exists(path));
  EXPECT_EQ(FileCount(), 1u);  // the temporary file is gone

  std::vector<std::vector<unsigned char>> decoded;
  const VideoInfo info = ProbeVideo(path, &decoded);
  EXPECT_EQ(info.frames, 40);
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.pixel_format, "yuv420p");
  EXPECT_NEAR(info.fps, 25, 1e-6);
  EXPECT_NEAR(info.duration_s, 40.0 / 25, 0.05);

  // the pixels: every decoded frame is the one written, in order, within the
  // loss of 4:2:0 H.264 (above 35 dB), and not its neighbour (the gradient
  // moves 4 px a frame)
  ASSERT_EQ(decoded.size(), 40u);
  double worst = 99, best_neighbour = 0;
  for (int k = 0; k < 40; ++k) {
    const double own = Psnr(Frame(opt.width, opt.height, k), decoded[k]);
    worst = std::min(worst, own);
    EXPECT_GT(own, 35) << "frame " << k;  // measured 38.4 dB
    const int other = k == 0 ? 1 : k - 1;
    const double neighbour = Psnr(Frame(opt.width, opt.height, other), decoded[k]);
    best_neighbour = std::max(best_neighbour, neighbour);
    EXPECT_LT(neighbour, own - 3) << "frame " << k << " against frame " << other;
  }
  std::printf(
      "decoded frames: PSNR at least %.1f dB against their own frame, at most %.1f dB "
      "against a neighbour\n",
      worst, best_neighbour);
}

TEST_F(VideoWriterTest, AbandonedWriterLeavesNoFile) {
  const std::string path = (dir_ / "abandoned.mp4").string();
  {
    VideoWriter video(path, {});
    video.AddFrame(Frame(640, 480, 0));
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(FileCount(), 0u);
}

// FFmpeg's process-wide log level: lowered to errors while writers or
// probes are alive, nested ones included, and the level found restored when
// the last one ends (video_writer.h)
TEST_F(VideoWriterTest, FfmpegLogLevelIsLoweredAndRestored) {
  const int before = av_log_get_level();
  av_log_set_level(AV_LOG_VERBOSE);
  {
    VideoWriter outer((dir_ / "outer.mp4").string(), {});
    EXPECT_EQ(av_log_get_level(), AV_LOG_ERROR);
    {
      VideoWriter inner((dir_ / "inner.mp4").string(), {});
      EXPECT_EQ(av_log_get_level(), AV_LOG_ERROR);
    }
    EXPECT_EQ(av_log_get_level(), AV_LOG_ERROR) << "restored while the outer writer lives";
  }
  EXPECT_EQ(av_log_get_level(), AV_LOG_VERBOSE);
  EXPECT_THROW(ProbeVideo((dir_ / "none.mp4").string()), std::exception);
  EXPECT_EQ(av_log_get_level(), AV_LOG_VERBOSE) << "after a probe that failed";
  av_log_set_level(before);
}

TEST_F(VideoWriterTest, UnwritablePathNamesTheFile) {
  // a parent that is a regular file cannot be created as a folder (kept
  // outside dir_, which must stay empty)
  const testing::TempDir other;
  const std::filesystem::path blocker = other.path() / "blocker";
  std::ofstream(blocker) << "not a folder";
  const std::string path = (blocker / "clip.mp4").string();
  try {
    VideoWriter video(path, {});
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::filesystem::remove(blocker);
  EXPECT_EQ(FileCount(), 0u);
}

TEST_F(VideoWriterTest, MissingFolderIsCreated) {
  const std::filesystem::path path = dir_ / "new_folder" / "clip.mp4";
  {
    VideoWriter video(path.string(), {});
    video.Close();
  }
  EXPECT_TRUE(std::filesystem::exists(path));
}

TEST_F(VideoWriterTest, BadSizesAndFramesAreClearErrors) {
  const std::string path = (dir_ / "bad.mp4").string();
  for (const auto& [w, h] : {std::pair{641, 480}, {640, 0}, {8192, 480}}) {
    VideoOptions opt;
    opt.width = w;
    opt.height = h;
    try {
      VideoWriter video(path, opt);
      FAIL() << "no exception for " << w << "x" << h;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("even number of pixels in 16..4096"), std::string::npos)
          << e.what();
    }
  }
  VideoOptions opt;
  opt.fps = 0;
  EXPECT_THROW(VideoWriter(path, opt), std::invalid_argument);
  VideoWriter video(path, {});
  EXPECT_THROW(video.AddFrame(Frame(320, 240, 0)), std::invalid_argument);
  EXPECT_EQ(video.frames_written(), 0);
}

TEST_F(VideoWriterTest, ProbeNamesAMissingFile) {
  const std::string path = (dir_ / "missing.mp4").string();
  try {
    ProbeVideo(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace pathwarp
