#include "pathwarp/tools/report_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "temp_dir.h"

namespace pathwarp {
namespace {

#ifdef PATHWARP_HAVE_SIM

ReplayReport SampleReport() {
  ReplayReport r;
  r.controller = "tracking";
  r.duration_s = 24;
  r.timestep_s = 0.002;
  r.realtime_factor = 150;
  r.tracking.max_position_error_m = 0.004;
  r.tracking.final_heading_error_deg = NAN;  // written as null
  r.slip.max_lateral_mps = 0.003;
  r.slip.wheels = {"front_left_wheel"};
  r.slip.max_slip_mps = {0.003};
  r.slip.off_ground_s = {0};
  r.collisions.count = 2;
  r.collisions.first_time_s = 3.5;
  r.collisions.pairs.push_back({"tractor_chassis", "obstacle0_part1", 3.5, 0.001});
  r.limits.max_steering_deg = 29.8;
  r.checks.push_back({"collision", 2, 0, false, "tractor_chassis hits obstacle0_part1"});
  r.checks.push_back({"max_slip", 0.003, 0.02, true, ""});
  r.feasible = false;
  OpenLoopFigures open;
  open.tracking.max_position_error_m = 0.01;
  r.open_loop = open;
  return r;
}

TEST(ReportIo, WritesTheContractsKeys) {
  const nlohmann::json j = nlohmann::json::parse(ReportToJson(SampleReport(), "out/x/plan.json"));
  EXPECT_EQ(j["format"], "pathwarp-replay/1");
  EXPECT_EQ(j["plan"], "out/x/plan.json");
  EXPECT_EQ(j["controller"], "tracking");
  EXPECT_EQ(j["duration_s"], 24);
  EXPECT_EQ(j["timestep_s"], 0.002);
  EXPECT_EQ(j["realtime_factor"], 150);
  EXPECT_EQ(j["feasible"], false);
  for (const char* key :
       {"max_position_error_m", "rms_position_error_m", "max_heading_error_deg",
        "max_hitch_error_deg", "final_position_error_m", "final_heading_error_deg"}) {
    EXPECT_TRUE(j["tracking"].contains(key)) << key;
  }
  EXPECT_TRUE(j["tracking"]["final_heading_error_deg"].is_null());
  EXPECT_EQ(j["slip"]["max_lateral_mps"], 0.003);
  EXPECT_TRUE(j["slip"].contains("max_longitudinal_mps"));
  EXPECT_EQ(j["collisions"]["count"], 2);
  EXPECT_EQ(j["collisions"]["first_time_s"], 3.5);
  EXPECT_EQ(j["collisions"]["pairs"][0]["obstacle_geom"], "obstacle0_part1");
  EXPECT_EQ(j["limits"]["max_steering_deg"], 29.8);
  EXPECT_TRUE(j["limits"].contains("max_jackknife_deg"));
  ASSERT_EQ(j["checks"].size(), 2u);
  EXPECT_EQ(j["checks"][0]["name"], "collision");
  EXPECT_EQ(j["checks"][0]["passed"], false);
  EXPECT_EQ(j["checks"][0]["value"], 2);
  EXPECT_EQ(j["checks"][0]["threshold"], 0);
  EXPECT_EQ(j["verdict"], "infeasible: collision");
  EXPECT_EQ(j["open_loop"]["max_position_error_m"], 0.01);
}

TEST(ReportIo, NoCollisionTimeIsNullAndFileIsWritten) {
  ReplayReport r = SampleReport();
  r.collisions = CollisionFigures();
  r.open_loop.reset();
  testing::TempDir dir;
  const std::string path = (dir.path() / "sub" / "report.json").string();
  WriteReportJson(r, "plan.json", path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json j = nlohmann::json::parse(text.str());
  EXPECT_TRUE(j["collisions"]["first_time_s"].is_null());
  EXPECT_TRUE(j["collisions"]["pairs"].empty());
  EXPECT_FALSE(j.contains("open_loop"));
}

#else

TEST(ReportIo, NeedsTheSimLibrary) { GTEST_SKIP() << "built without PATHWARP_BUILD_SIM"; }

#endif

}  // namespace
}  // namespace pathwarp
