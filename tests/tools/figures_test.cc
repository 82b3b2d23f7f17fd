#include "pathwarp/tools/figures.h"

#include <cairo/cairo.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/is_valid.h"
#include "pathwarp/planner/plan_scenario.h"
#include "planner/test_scenarios.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

namespace fs = std::filesystem;
using ::pathwarp::testing::ReadAll;
using ::pathwarp::testing::TempDir;

constexpr double kDeg = std::numbers::pi / 180.0;

// the paper's docking (same vehicle, start, goal and guess as tt-dock-free)
// with steering and jackknife limits and a thin U-shaped dock as scenery
Scenario DockScenario() {
  Scenario s = ::pathwarp::testing::PaperDockFree();
  s.name = "figures-dock";
  s.limits.steering = 30 * kDeg;
  s.limits.jackknife = 60 * kDeg;
  s.obstacles = {
      {{63, -42}, {97, -42}, {97, -14}, {92, -14}, {92, -37}, {68, -37}, {68, -14}, {63, -14}}};
  s.collision_points = 0;  // the dock is scenery: the planner ignores it
  return s;
}

// a plan made up of smooth states (no solver), for vehicle variants
Plan SyntheticPlan(const Scenario& s, int points) {
  const int n = s.vehicle.num_states();
  Plan plan;
  plan.scenario = s.name;
  plan.t = Eigen::VectorXd::LinSpaced(points, 0, 1);
  plan.states = Eigen::MatrixXd::Zero(points, n);
  for (int i = 0; i < points; ++i) {
    const double t = plan.t[i];
    plan.states(i, 0) = 150 * t;
    plan.states(i, 1) = 40 * std::sin(std::numbers::pi * t);
    plan.states(i, 2) = 0.4 * std::sin(2 * std::numbers::pi * t);
    for (int k = 3; k < n; ++k) plan.states(i, k) = 0.5 * std::sin((k - 2) * 3.0 * t);
  }
  plan.summary.status = SolverStatus::kMaxIterations;
  plan.summary.iterations = 100;
  plan.summary.end_point_error = 1.5;
  plan.summary.max_violation = 0.25;
  return plan;
}

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using Image = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

// decodes a PNG file; null on failure
Image LoadPng(const std::string& path) {
  Image image(cairo_image_surface_create_from_png(path.c_str()));
  if (cairo_surface_status(image.get()) != CAIRO_STATUS_SUCCESS) return nullptr;
  return image;
}

// all pixels as 0xRRGGBB (alpha dropped; the figures are opaque)
std::vector<uint32_t> Pixels(cairo_surface_t* image) {
  cairo_surface_flush(image);
  const int w = cairo_image_surface_get_width(image);
  const int h = cairo_image_surface_get_height(image);
  const int stride = cairo_image_surface_get_stride(image);
  const unsigned char* data = cairo_image_surface_get_data(image);
  std::vector<uint32_t> pixels;
  pixels.reserve(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y) {
    const uint32_t* row = reinterpret_cast<const uint32_t*>(data + y * stride);
    for (int x = 0; x < w; ++x) pixels.push_back(row[x] & 0xffffff);
  }
  return pixels;
}

// pixels within `tolerance` (per 8-bit channel) of colour c
int CountNear(const std::vector<uint32_t>& pixels, const FigureColor& c, int tolerance = 12) {
  const int r = static_cast<int>(std::lround(c.r * 255));
  const int g = static_cast<int>(std::lround(c.g * 255));
  const int b = static_cast<int>(std::lround(c.b * 255));
  int count = 0;
  for (uint32_t p : pixels) {
    const int pr = (p >> 16) & 0xff, pg = (p >> 8) & 0xff, pb = p & 0xff;
    if (std::abs(pr - r) <= tolerance && std::abs(pg - g) <= tolerance &&
        std::abs(pb - b) <= tolerance) {
      ++count;
    }
  }
  return count;
}

size_t DistinctColors(const std::vector<uint32_t>& pixels) {
  return std::set<uint32_t>(pixels.begin(), pixels.end()).size();
}

std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

void ExpectSvg(const std::string& svg, const std::string& what) {
  EXPECT_TRUE(svg.rfind("<?xml", 0) == 0 || svg.rfind("<svg", 0) == 0) << what;
  EXPECT_NE(svg.find("<svg"), std::string::npos) << what;
  EXPECT_NE(svg.find("</svg>"), std::string::npos) << what;
}

class FiguresTest : public ::testing::Test {
 protected:
  // one real plan for the whole suite
  static void SetUpTestSuite() {
    scenario_ = new Scenario(DockScenario());
    plan_ = new Plan(PlanScenario(*scenario_));
  }
  static void TearDownTestSuite() {
    delete plan_;
    delete scenario_;
  }
  // a failed SetUpTestSuite must fail every test, not skip it
  void SetUp() override { ASSERT_NE(plan_, nullptr) << "planning the test scenario failed"; }
  static const Scenario* scenario_;
  static const Plan* plan_;
};
const Scenario* FiguresTest::scenario_ = nullptr;
const Plan* FiguresTest::plan_ = nullptr;

TEST_F(FiguresTest, WritesFourDecodableFiles) {
  TempDir dir;
  const fs::path out = dir.path() / "new" / "figures";  // created on demand
  WritePlanFigures(*scenario_, *plan_, out.string());
  EXPECT_EQ(Listing(out),
            (std::vector<std::string>{"angles.png", "angles.svg", "path.png", "path.svg"}));

  const FigureOptions defaults;
  for (const char* name : {"path.png", "angles.png"}) {
    const Image image = LoadPng((out / name).string());
    ASSERT_NE(image, nullptr) << name;
    EXPECT_EQ(cairo_image_surface_get_width(image.get()), defaults.width) << name;
    EXPECT_EQ(cairo_image_surface_get_height(image.get()), defaults.height) << name;
  }
  for (const char* name : {"path.svg", "angles.svg"}) {
    ExpectSvg(ReadAll((out / name).string()), name);
  }
}

TEST_F(FiguresTest, PathFigureShowsVehicleObstaclesAndGoal) {
  TempDir dir;
  WritePlanFigures(*scenario_, *plan_, dir.path().string());
  const Image image = LoadPng((dir.path() / "path.png").string());
  ASSERT_NE(image, nullptr);
  const std::vector<uint32_t> pixels = Pixels(image.get());
  EXPECT_GT(DistinctColors(pixels), 200u);
  EXPECT_GT(CountNear(pixels, BodyColor(0)), 300);           // tractor outlines and trace
  EXPECT_GT(CountNear(pixels, BodyColor(1)), 300);           // trailer
  EXPECT_GT(CountNear(pixels, {0.78, 0.78, 0.78}, 3), 500);  // obstacle fill
  EXPECT_GT(CountNear(pixels, {0.84, 0.11, 0.11}), 50);      // goal
  // mostly white background
  const int white = CountNear(pixels, {1, 1, 1}, 2);
  EXPECT_GT(white, static_cast<int>(pixels.size() / 3));
  EXPECT_LT(white, static_cast<int>(pixels.size() * 98 / 100));
}

TEST_F(FiguresTest, AnglesFigureShowsCurvesAndLimits) {
  const RenderedFigure figure = RenderAnglesFigure(*scenario_, *plan_);
  ExpectSvg(figure.svg, "angles.svg");
  TempDir dir;
  const std::string png = dir.Write("angles.png", figure.png);
  const Image image = LoadPng(png);
  ASSERT_NE(image, nullptr);
  const std::vector<uint32_t> pixels = Pixels(image.get());
  EXPECT_GT(DistinctColors(pixels), 100u);
  EXPECT_GT(CountNear(pixels, BodyColor(0)), 300);  // steering curve and its limits
  EXPECT_GT(CountNear(pixels, BodyColor(1)), 300);  // jackknife curve and its limits
}

TEST_F(FiguresTest, OptionsSetSize) {
  FigureOptions options;
  options.width = 640;
  options.height = 480;
  options.outline_interval = 20;
  for (const RenderedFigure& figure : {RenderPathFigure(*scenario_, *plan_, options),
                                       RenderAnglesFigure(*scenario_, *plan_, options)}) {
    TempDir dir;
    const Image image = LoadPng(dir.Write("f.png", figure.png));
    ASSERT_NE(image, nullptr);
    EXPECT_EQ(cairo_image_surface_get_width(image.get()), 640);
    EXPECT_EQ(cairo_image_surface_get_height(image.get()), 480);
  }
}

TEST_F(FiguresTest, UnwritableDirectoryThrowsAndLeavesNothing) {
  TempDir dir;
  // the "directory" is below a regular file: it cannot be created, even by root
  const std::string file = dir.Write("not_a_dir", "x");
  const std::string out = file + "/figures";
  try {
    WritePlanFigures(*scenario_, *plan_, out);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("path.svg"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Listing(dir.path()), std::vector<std::string>{"not_a_dir"});
  EXPECT_EQ(ReadAll(file), "x");
}

TEST_F(FiguresTest, ReadOnlyDirectoryThrowsAndLeavesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "root can write anywhere";
  TempDir dir;
  const fs::path locked = dir.path() / "locked";
  fs::create_directories(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
  EXPECT_THROW(WritePlanFigures(*scenario_, *plan_, locked.string()), std::runtime_error);
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_TRUE(Listing(locked).empty());
}

TEST_F(FiguresTest, BadInputThrowsInvalidArgument) {
  Plan wrong_columns = *plan_;
  wrong_columns.states = plan_->states.leftCols(4);
  EXPECT_THROW(RenderPathFigure(*scenario_, wrong_columns), std::invalid_argument);
  EXPECT_THROW(RenderAnglesFigure(*scenario_, wrong_columns), std::invalid_argument);

  Plan empty = *plan_;
  empty.t.resize(0);
  empty.states.resize(0, 5);
  EXPECT_THROW(RenderPathFigure(*scenario_, empty), std::invalid_argument);

  Scenario short_goal = *scenario_;
  short_goal.goal = Eigen::VectorXd::Zero(4);
  EXPECT_THROW(RenderPathFigure(short_goal, *plan_), std::invalid_argument);

  FigureOptions tiny;
  tiny.width = 10;
  EXPECT_NE(ValidationError(tiny), "");
  EXPECT_THROW(RenderPathFigure(*scenario_, *plan_, tiny), std::invalid_argument);
  FigureOptions zero_interval;
  zero_interval.outline_interval = 0;
  EXPECT_NE(ValidationError(zero_interval), "");
  EXPECT_EQ(ValidationError(FigureOptions()), "");

  // a bad input is found before any file is written
  TempDir dir;
  EXPECT_THROW(WritePlanFigures(*scenario_, wrong_columns, (dir.path() / "out").string()),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir.path() / "out"));
}

TEST(FiguresVariantsTest, CarWithoutTrailersAndLongSteerableTrain) {
  // a car: no jackknife, no obstacles, no limits
  Scenario car = DockScenario();
  car.name = "car";
  car.vehicle.trailers.clear();
  car.obstacles.clear();
  car.limits = {};
  car.start = Eigen::VectorXd::Zero(4);
  car.goal = Eigen::VectorXd::Zero(4);
  car.goal << 150, 0, 0, 0;

  // three trailers, the second one steerable
  Scenario train = DockScenario();
  train.name = "train";
  train.vehicle.trailers.resize(3, train.vehicle.trailers[0]);
  train.vehicle.trailers[1].steerable = true;
  train.vehicle.trailers[2].hitch_offset = -5;
  train.limits.trailer_steering = 25 * kDeg;
  train.start = Eigen::VectorXd::Zero(train.vehicle.num_states());
  train.goal = Eigen::VectorXd::Zero(train.vehicle.num_states());
  train.goal.head(2) << 150, 0;

  for (const Scenario* s : {&car, &train}) {
    Plan plan = SyntheticPlan(*s, 41);
    plan.states.row(7).setConstant(std::nan(""));  // left out, no crash
    TempDir dir;
    WritePlanFigures(*s, plan, dir.path().string());
    for (const char* name : {"path.png", "angles.png"}) {
      const Image image = LoadPng((dir.path() / name).string());
      ASSERT_NE(image, nullptr) << s->name << " " << name;
      const std::vector<uint32_t> pixels = Pixels(image.get());
      EXPECT_GT(DistinctColors(pixels), 50u) << s->name << " " << name;
      EXPECT_GT(CountNear(pixels, BodyColor(0)), 100) << s->name << " " << name;
    }
    ExpectSvg(ReadAll((dir.path() / "path.svg").string()), s->name);
  }
}

}  // namespace
}  // namespace pathwarp
