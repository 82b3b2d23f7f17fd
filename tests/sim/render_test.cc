#include "pathwarp/sim/render.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "pathwarp/sim/image_io.h"
#include "pathwarp/sim/mujoco_model.h"
#include "sim/look_at.h"
#include "sim/synthetic_replay.h"

namespace pathwarp {
namespace {

// MuJoCo warnings raised through mju_user_warning fail the test that raised them
std::vector<std::string>* g_warnings = nullptr;
void RecordWarning(const char* msg) {
  if (g_warnings) g_warnings->push_back(msg);
}

class RenderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    g_warnings = &warnings_;
    hook_.emplace(RecordWarning);
    replay_ = testing::MakeStraightReplay();
    m_ = replay_.model.get();
    d_ = MakeData(m_);
    SetFrame(0);
  }
  void TearDown() override {
    for (const std::string& w : warnings_) ADD_FAILURE() << "MuJoCo warning: " << w;
    hook_.reset();
    g_warnings = nullptr;
  }

  void SetFrame(size_t i) {
    const std::vector<double>& q = replay_.recording.frames[i].qpos;
    std::copy(q.begin(), q.end(), d_->qpos);
    mj_forward(m_, d_.get());
  }

  std::vector<std::string> warnings_;
  std::optional<ScopedMujocoWarningHandler> hook_;
  testing::SyntheticReplay replay_;
  const mjModel* m_ = nullptr;
  MjDataPtr d_;
};

struct Pixel {
  int r, g, b;
};
Pixel At(std::span<const unsigned char> rgb, int width, int x, int y) {
  const size_t i = 3 * (static_cast<size_t>(y) * width + x);
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

// the tractor's translucent orange (material rgba 0.85 0.33 0.18 0.5) over
// the grey ground, under any of the scene's lighting: red well above green
// and blue, green not below blue (which rules out the magenta driven trace)
bool IsTractorColour(const Pixel& p) { return p.r - p.g > 45 && p.r - p.b > 70 && p.g >= p.b; }

// pixel (column, row from the top) where MuJoCo's OpenGL camera of the last
// render projects world point p_W: the camera frame and frustum of
// mjvScene::camera[0], with the frustum's width matched to the aspect ratio
// as mjr_render does
Eigen::Vector2d Project(const mjvScene& scn, int width, int height, const Eigen::Vector3d& p_W) {
  const mjvGLCamera& c = scn.camera[0];
  const Eigen::Vector3d eye(c.pos[0], c.pos[1], c.pos[2]);
  const Eigen::Vector3d forward(c.forward[0], c.forward[1], c.forward[2]);
  const Eigen::Vector3d up(c.up[0], c.up[1], c.up[2]);
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::Vector3d v = p_W - eye;
  const double depth = v.dot(forward);
  const double x_near = v.dot(right) * c.frustum_near / depth;
  const double y_near = v.dot(up) * c.frustum_near / depth;
  const double half_width =
      0.5 * (c.frustum_top - c.frustum_bottom) * static_cast<double>(width) / height;
  const double left = c.frustum_center - half_width;
  return {(x_near - left) / (2 * half_width) * width,
          (c.frustum_top - y_near) / (c.frustum_top - c.frustum_bottom) * height};
}

// centroid of the tractor-coloured pixels and their count
std::pair<Eigen::Vector2d, int> TractorPixels(std::span<const unsigned char> rgb, int width,
                                              int height) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      if (IsTractorColour(At(rgb, width, x, y))) {
        sum += Eigen::Vector2d(x + 0.5, y + 0.5);
        ++n;
      }
    }
  }
  return {n > 0 ? Eigen::Vector2d(sum / n) : sum, n};
}

TEST_F(RenderTest, FrameIsNotBlank) {
  RendererOptions opt;
  opt.width = 320;
  opt.height = 240;
  OffscreenRenderer renderer(m_, opt);
  CameraPose top;
  top.model_camera = "top";
  renderer.SetCamera(top);
  const std::span<const unsigned char> rgb = renderer.Render(d_.get());
  ASSERT_EQ(rgb.size(), 320u * 240u * 3u);
  std::set<int> colours;
  for (size_t i = 0; i < rgb.size(); i += 3)
    colours.insert(rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2]);
  EXPECT_GT(colours.size(), 50u);
  WritePng(testing::LookAtPath("render_model_top.png"), 320, 240, rgb);
}

// the tractor's chassis centre, projected with the camera MuJoCo used, lands
// on tractor-coloured pixels, and their centroid is near it
void ExpectTractorAtProjection(OffscreenRenderer& renderer, const mjModel* m, const mjData* d,
                               const std::string& png) {
  const std::span<const unsigned char> rgb = renderer.Render(d);
  const int w = renderer.width(), h = renderer.height();
  WritePng(png, w, h, rgb);
  const int chassis = mj_name2id(m, mjOBJ_GEOM, "tractor_chassis");
  ASSERT_GE(chassis, 0);
  // top face centre: visible from above
  const Eigen::Vector3d p_W(d->geom_xpos[3 * chassis], d->geom_xpos[3 * chassis + 1],
                            d->geom_xpos[3 * chassis + 2] + m->geom_size[3 * chassis + 2]);
  const Eigen::Vector2d uv = Project(renderer.scene(), w, h, p_W);
  ASSERT_GE(uv.x(), 0);
  ASSERT_LT(uv.x(), w);
  ASSERT_GE(uv.y(), 0);
  ASSERT_LT(uv.y(), h);
  EXPECT_TRUE(IsTractorColour(At(rgb, w, static_cast<int>(uv.x()), static_cast<int>(uv.y()))))
      << "pixel at the projection (" << uv.transpose() << ") is not the tractor's colour";
  const auto [centroid, count] = TractorPixels(rgb, w, h);
  EXPECT_GT(count, 50);
  EXPECT_LT((centroid - uv).norm(), 0.06 * w)
      << "tractor pixels centred at " << centroid.transpose() << ", projection at "
      << uv.transpose();
}

TEST_F(RenderTest, TractorAppearsWhereTheTopCameraProjectsIt) {
  RendererOptions opt;
  OffscreenRenderer renderer(m_, opt);
  // a free camera looking down at an angle, framing the start
  Eigen::AlignedBox3d box(Eigen::Vector3d(-1, -1.5, 0), Eigen::Vector3d(2.5, 1.5, 0.3));
  renderer.SetCamera(FrameBox(m_, box, opt.width, opt.height, 90, -70));
  for (const size_t frame : {size_t{0}, replay_.recording.frames.size() - 1}) {
    SetFrame(frame);
    ExpectTractorAtProjection(renderer, m_, d_.get(),
                              testing::LookAtPath("render_top_" + std::to_string(frame) + ".png"));
  }
}

TEST_F(RenderTest, TractorAppearsWhereTheChaseCameraProjectsIt) {
  RendererOptions opt;
  OffscreenRenderer renderer(m_, opt);
  CameraPose chase;
  chase.model_camera = "chase";
  renderer.SetCamera(chase);
  SetFrame(replay_.recording.frames.size() - 1);
  ExpectTractorAtProjection(renderer, m_, d_.get(), testing::LookAtPath("render_chase.png"));
}

TEST_F(RenderTest, OverlayIsDrawnInItsColours) {
  RendererOptions opt;
  opt.width = 320;
  opt.height = 240;
  OffscreenRenderer renderer(m_, opt);
  renderer.SetCamera(
      FrameBox(m_, Eigen::AlignedBox3d(Eigen::Vector3d(-1, -2, 0), Eigen::Vector3d(3, 2, 0.3)),
               opt.width, opt.height));
  const std::vector<Eigen::Vector2d> line = {{-0.8, -1.5}, {2.5, -1.5}};
  Overlay overlay;
  overlay.polylines.push_back({line, {1, 0, 1, 1}, 4});
  OverlayBox box;
  box.p_WC = {2, 1.5, 0.1};
  box.half_size = {0.2, 0.2, 0.1};
  box.rgba = {0, 1, 0, 1};
  overlay.boxes.push_back(box);
  overlay.text_labels = "time";
  overlay.text_values = "1.00 s";
  const std::span<const unsigned char> rgb = renderer.Render(d_.get(), overlay);
  int magenta = 0, green = 0;
  for (size_t i = 0; i < rgb.size(); i += 3) {
    if (rgb[i] > 230 && rgb[i + 1] < 30 && rgb[i + 2] > 230) ++magenta;
    if (rgb[i] < 30 && rgb[i + 1] > 230 && rgb[i + 2] < 30) ++green;
  }
  EXPECT_GT(magenta, 200);  // about 4 px x 200 px
  EXPECT_GT(green, 100);
  WritePng(testing::LookAtPath("render_overlay.png"), opt.width, opt.height, rgb);
}

TEST_F(RenderTest, UnknownCameraListsTheValidOnes) {
  OffscreenRenderer renderer(m_, {});
  CameraPose pose;
  pose.model_camera = "side";
  try {
    renderer.SetCamera(pose);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'side'"), std::string::npos) << what;
    EXPECT_NE(what.find("top, chase"), std::string::npos) << what;
  }
}

TEST_F(RenderTest, AbsurdSizesAreClearErrors) {
  for (const auto& [w, h] : {std::pair{0, 480}, {640, 8}, {100000, 480}, {640, -2}}) {
    RendererOptions opt;
    opt.width = w;
    opt.height = h;
    try {
      OffscreenRenderer renderer(m_, opt);
      FAIL() << "no exception for " << w << "x" << h;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("16..4096"), std::string::npos) << e.what();
    }
  }
  RendererOptions opt;
  opt.multisamples = 3;
  EXPECT_THROW(OffscreenRenderer(m_, opt), std::invalid_argument);
}

TEST_F(RenderTest, TwoRenderersInOneThread) {
  RendererOptions small;
  small.width = 64;
  small.height = 48;
  OffscreenRenderer a(m_, small);
  OffscreenRenderer b(m_, {});
  EXPECT_EQ(a.Render(d_.get()).size(), 64u * 48u * 3u);
  EXPECT_EQ(b.Render(d_.get()).size(), 640u * 480u * 3u);
  EXPECT_EQ(a.Render(d_.get()).size(), 64u * 48u * 3u);
}

}  // namespace
}  // namespace pathwarp
