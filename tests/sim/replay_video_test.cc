#include "pathwarp/sim/replay_video.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/sim/image_io.h"
#include "pathwarp/sim/video_writer.h"
#include "sim/synthetic_replay.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;

class ReplayVideoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    replay_ = testing::MakeStraightReplay(46, 30, 0.5);  // 1.5 s
    dir_ = fs::temp_directory_path() /
           (std::string("pathwarp_replay_video_test_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    opt_.width = 320;
    opt_.height = 240;
    opt_.progress = ProgressMode::kNone;
  }
  void TearDown() override { fs::remove_all(dir_); }

  size_t FileCount() const {
    return static_cast<size_t>(
        std::distance(fs::directory_iterator(dir_), fs::directory_iterator()));
  }

  testing::SyntheticReplay replay_;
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
  fs::copy_file(dir_ / "replay_final.png", "/tmp/pathwarp_replay_top_final.png",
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
  const std::filesystem::path blocker =
      std::filesystem::temp_directory_path() / ("pathwarp_blocker_" + std::to_string(::getpid()));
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

TEST_F(ReplayVideoTest, StillOfOneFrame) {
  const std::string png = (dir_ / "still.png").string();
  opt_.width = 640;
  opt_.height = 480;
  RenderStill(replay_.model.get(), replay_.recording, 1.0, opt_, png);
  const RgbImage still = ReadPng(png);
  EXPECT_EQ(still.width, 640);
  fs::copy_file(png, "/tmp/pathwarp_still_top.png", fs::copy_options::overwrite_existing);
  opt_.camera = "chase";
  RenderStill(replay_.model.get(), replay_.recording, 1.0, opt_, png);
  fs::copy_file(png, "/tmp/pathwarp_still_chase.png", fs::copy_options::overwrite_existing);
}

TEST(ParseImageSizeTest, ParsesAndRejects) {
  EXPECT_EQ(ParseImageSize("1280x720"), std::make_pair(1280, 720));
  EXPECT_THROW(ParseImageSize("1280"), std::invalid_argument);
  EXPECT_THROW(ParseImageSize("1280x720x3"), std::invalid_argument);
  EXPECT_THROW(ParseImageSize("-4x3"), std::invalid_argument);
}

}  // namespace
}  // namespace pathwarp
