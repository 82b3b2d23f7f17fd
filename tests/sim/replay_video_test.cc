#include "pathwarp/sim/replay_video.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/sim/image_io.h"
#include "pathwarp/sim/video_writer.h"
#include "sim/look_at.h"
#include "sim/synthetic_replay.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;

class ReplayVideoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    replay_ = testing::MakeStraightReplay(46, 30, 0.5);  // 1.5 s
    dir_ = tmp_.path();                                  // a fresh folder of this test's own
    opt_.width = 320;
    opt_.height = 240;
    opt_.progress = ProgressMode::kNone;
  }

  size_t FileCount() const {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }

  testing::SyntheticReplay replay_;
  ::pathwarp::testing::TempDir tmp_;
  fs::path dir_;
  RenderOptions opt_;
};

TEST_F(ReplayVideoTest, VideoHasOneFramePerRecordedFrameAndStills) {
  const std::string mp4 = (dir_ / "replay.mp4").string();
  opt_.snapshot_times_s = {0.5};
  RenderReplayVideo(replay_.model.get(), replay_.recording, opt_, mp4);
  const VideoInfo info = ProbeVideo(mp4);
  EXPECT_EQ(info.frames, 46);
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_NEAR(info.fps, 30, 1e-6);
  const RgbImage still = ReadPng((dir_ / "replay_t0.50s.png").string());
  EXPECT_EQ(still.width, 320);
  const RgbImage final_frame = ReadPng((dir_ / "replay_final.png").string());
  EXPECT_EQ(final_frame.height, 240);
  EXPECT_EQ(FileCount(), 3u);
  // for looking at
  fs::copy_file(dir_ / "replay_final.png", testing::LookAtPath("replay_top_final.png"),
                fs::copy_options::overwrite_existing);
}

TEST_F(ReplayVideoTest, VideoRateResamplesTheRecording) {
  const std::string mp4 = (dir_ / "replay.mp4").string();
  opt_.fps = 10;
  opt_.camera = "chase";
  opt_.final_still = false;
  RenderReplayVideo(replay_.model.get(), replay_.recording, opt_, mp4);
  const VideoInfo info = ProbeVideo(mp4);
  EXPECT_EQ(info.frames, 16);  // 1.5 s at 10 frames/s, both ends
  EXPECT_NEAR(info.fps, 10, 1e-6);
}

TEST_F(ReplayVideoTest, ProgressLinesWhenNotATerminal) {
  const std::string mp4 = (dir_ / "replay.mp4").string();
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  opt_.progress = ProgressMode::kLines;
  opt_.progress_stream = log;
  opt_.final_still = false;
  RenderReplayVideo(replay_.model.get(), replay_.recording, opt_, mp4);
  std::rewind(log);
  std::string text(4096, '\0');
  text.resize(std::fread(text.data(), 1, text.size(), log));
  std::fclose(log);
  EXPECT_NE(text.find("46/46 frames (100%)"), std::string::npos) << text;
  EXPECT_EQ(text.find('\r'), std::string::npos) << text;
}

TEST_F(ReplayVideoTest, BadInputsAreClearErrorsAndLeaveNoFile) {
  const std::string mp4 = (dir_ / "replay.mp4").string();
  const auto expect_error = [&](const RenderOptions& opt, const std::string& path,
                                const std::string& needle) {
    try {
      RenderReplayVideo(replay_.model.get(), replay_.recording, opt, path);
      ADD_FAILURE() << "no exception, expected one mentioning " << needle;
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_EQ(FileCount(), 0u);
  };
  RenderOptions camera = opt_;
  camera.camera = "birdseye";
  expect_error(camera, mp4, "unknown camera 'birdseye': expected one of top, chase");
  RenderOptions size = opt_;
  size.width = 100000;
  expect_error(size, mp4, "width: expected an even number of pixels in 16..4096, got 100000");
  size = opt_;
  size.height = 241;
  expect_error(size, mp4, "height");
  RenderOptions snapshot = opt_;
  snapshot.snapshot_times_s = {9};
  expect_error(snapshot, mp4, "snapshot time 9 s is outside the recording");
  // a parent that is a regular file (kept outside dir_, which must stay empty)
  const ::pathwarp::testing::TempDir other;
  const std::filesystem::path blocker = other.path() / "blocker";
  std::ofstream(blocker) << "not a folder";
  const std::string unwritable = (blocker / "replay.mp4").string();
  expect_error(opt_, unwritable, unwritable);
  std::filesystem::remove(blocker);

  ReplayRecording wrong = replay_.recording;
  wrong.frames[3].qpos.pop_back();
  try {
    RenderReplayVideo(replay_.model.get(), wrong, opt_, mp4);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 3"), std::string::npos) << e.what();
  }
  EXPECT_EQ(FileCount(), 0u);
}

TEST_F(ReplayVideoTest, MissingFolderIsCreated) {
  const std::filesystem::path mp4 = dir_ / "new" / "folder" / "replay.mp4";
  RenderReplayVideo(replay_.model.get(), replay_.recording, opt_, mp4.string());
  EXPECT_TRUE(std::filesystem::exists(mp4));
}

// share of pixels whose colours differ by more than 30 levels in a channel
double ChangedShare(const RgbImage& a, const RgbImage& b) {
  EXPECT_EQ(a.rgb.size(), b.rgb.size());
  size_t changed = 0;
  for (size_t i = 0; i + 2 < std::min(a.rgb.size(), b.rgb.size()); i += 3) {
    for (int c = 0; c < 3; ++c) {
      if (std::abs(int{a.rgb[i + c]} - int{b.rgb[i + c]}) > 30) {
        ++changed;
        break;
      }
    }
  }
  return static_cast<double>(changed) / (a.rgb.size() / 3);
}

// the tractor's translucent orange over the grey ground (render_test.cc):
// the share of such pixels and their centroid (fractions of the image)
struct TractorPixels {
  double share = 0;
  double x = 0, y = 0;
};
TractorPixels FindTractor(const RgbImage& im) {
  TractorPixels t;
  size_t n = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const unsigned char* p = im.rgb.data() + 3 * (static_cast<size_t>(y) * im.width + x);
      if (p[0] - p[1] > 45 && p[0] - p[2] > 70 && p[1] >= p[2]) {
        ++n;
        t.x += (x + 0.5) / im.width;
        t.y += (y + 0.5) / im.height;
      }
    }
  }
  if (n > 0) t.x /= n, t.y /= n;
  t.share = static_cast<double>(n) / (static_cast<double>(im.width) * im.height);
  return t;
}

// share of the pixels of the image's top fifth, right of the overlay's text
// table, with the sky's light blue (blue well above red)
double SkyShareOfTopRows(const RgbImage& im) {
  size_t n = 0, sky = 0;
  for (int y = 0; y < im.height / 5; ++y) {
    for (int x = im.width / 3; x < im.width; ++x) {
      const unsigned char* p = im.rgb.data() + 3 * (static_cast<size_t>(y) * im.width + x);
      ++n;
      if (p[2] - p[0] > 20) ++sky;
    }
  }
  return n > 0 ? static_cast<double>(sky) / n : 0;
}

// a still of each camera: the size asked for, the tractor in view, the chase
// camera's picture not the top camera's, and a later time not the same
// picture (the chase camera follows the tractor, the ground moves under it)
TEST_F(ReplayVideoTest, StillOfOneFrame) {
  const std::string png = (dir_ / "still.png").string();
  opt_.width = 640;
  opt_.height = 480;
  RenderStill(replay_.model.get(), replay_.recording, 1.0, opt_, png);
  const RgbImage top = ReadPng(png);
  EXPECT_EQ(top.width, 640);
  EXPECT_EQ(top.height, 480);
  fs::copy_file(png, testing::LookAtPath("still_top.png"), fs::copy_options::overwrite_existing);
  opt_.camera = "chase";
  RenderStill(replay_.model.get(), replay_.recording, 1.0, opt_, png);
  const RgbImage chase = ReadPng(png);
  fs::copy_file(png, testing::LookAtPath("still_chase.png"), fs::copy_options::overwrite_existing);
  EXPECT_EQ(chase.width, 640);
  EXPECT_EQ(chase.height, 480);
  RenderStill(replay_.model.get(), replay_.recording, 0.0, opt_, png);
  const RgbImage chase_start = ReadPng(png);

  const TractorPixels t_top = FindTractor(top), t_chase = FindTractor(chase);
  const double differ = ChangedShare(top, chase);
  std::printf(
      "stills at 1 s: tractor %.3f of the top view at (%.2f, %.2f), %.3f of the chase "
      "view at (%.2f, %.2f); %.3f of the pixels differ between them\n",
      t_top.share, t_top.x, t_top.y, t_chase.share, t_chase.x, t_chase.y, differ);
  EXPECT_GT(t_top.share, 0.01);
  EXPECT_GT(t_chase.share, 0.01);
  // the chase camera, behind and above the tractor, sees it in the middle of
  // the lower half, and the sky above the horizon (the top camera sees none)
  EXPECT_NEAR(t_chase.x, 0.5, 0.05);
  EXPECT_GT(t_chase.y, 0.5);
  EXPECT_GT(SkyShareOfTopRows(chase), 0.5);
  EXPECT_LT(SkyShareOfTopRows(top), 0.05);
  EXPECT_GT(differ, 0.5);
  // the tractor stays framed as it drives
  const TractorPixels t_start = FindTractor(chase_start);
  EXPECT_NEAR(t_start.share, t_chase.share, 0.5 * t_chase.share);
  EXPECT_NEAR(t_start.x, t_chase.x, 0.05);
}

TEST(ParseImageSizeTest, ParsesAndRejects) {
  EXPECT_EQ(ParseImageSize("1280x720"), std::make_pair(1280, 720));
  EXPECT_THROW(ParseImageSize("1280"), std::invalid_argument);
  EXPECT_THROW(ParseImageSize("1280x720x3"), std::invalid_argument);
  EXPECT_THROW(ParseImageSize("-4x3"), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
