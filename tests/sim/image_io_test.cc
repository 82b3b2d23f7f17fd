#include "pathwarp/sim/image_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;

TEST(ImageIoTest, PngRoundTripsExactly) {
  const testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  const int w = 37, h = 21;  // odd sizes: rows are not padded
  std::vector<unsigned char> rgb(w * h * 3);
  for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<unsigned char>(i * 7 % 251);
  const std::string path = (dir / "still.png").string();
  WritePng(path, w, h, rgb);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  const RgbImage back = ReadPng(path);
  EXPECT_EQ(back.width, w);
  EXPECT_EQ(back.height, h);
  EXPECT_EQ(back.rgb, rgb);
}

TEST(ImageIoTest, ErrorsNameTheFileAndLeaveNothing) {
  const testing::TempDir tmp;
  const fs::path& dir = tmp.path();
  const std::vector<unsigned char> rgb(4 * 4 * 3, 0);
  const std::string unwritable = (dir / "missing" / "still.png").string();
  try {
    WritePng(unwritable, 4, 4, rgb);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(unwritable), std::string::npos) << e.what();
  }
  EXPECT_THROW(WritePng((dir / "short.png").string(), 5, 4, rgb), std::invalid_argument);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 0);
  EXPECT_THROW(ReadPng((dir / "none.png").string()), std::runtime_error);
}

}  // namespace
}  // namespace pathwarp
