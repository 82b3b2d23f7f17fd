// Scenarios with mesh files: the dock as a mesh plans and replays like its
// polygon twin (tt-dock-collision); bad meshes are one clear InputError.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pathwarp/planner/polygon.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/tools/input_error.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"
#include "pathwarp/tools/text_file.h"
#include "sim/mesh_files.h"
#include "tools/temp_dir.h"

namespace pathwarp {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(PATHWARP_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

// tt-dock-collision with its obstacles replaced by `environment` (and any
// other replacement), written into dir
std::string MeshTwin(const testing::TempDir& dir, const std::string& environment,
                     const std::string& extra = "") {
  std::string text = ReadTextFile(ScenarioPath("tt-dock-collision"));
  const size_t from = text.find("obstacles:");
  const size_t to = text.find("collision_points:");
  text = text.substr(0, from) + "environment: " + environment + "\n" + extra + text.substr(to);
  return dir.Write("twin.yaml", text);
}

TEST(MeshScenarioTest, DockMeshPlansAndReplaysLikeThePolygonTwin) {
  testing::TempDir dir;
  testing::WriteBinaryStl(testing::DockMesh(12), (dir.path() / "dock.stl").string());
  Scenario mesh_s, poly_s;
  const Plan mesh_plan =
      PlanScenarioFile(MeshTwin(dir, "{mesh: dock.stl, scale: 1, up: z}"), &mesh_s);
  const Plan poly_plan = PlanScenarioFile(ScenarioPath("tt-dock-collision"), &poly_s);
  ASSERT_EQ(mesh_s.obstacles.size(), 1u);
  const double twin = std::abs(SignedArea(poly_s.obstacles[0]));
  EXPECT_NEAR(std::abs(SignedArea(mesh_s.obstacles[0])), twin, 0.01 * twin);
  EXPECT_EQ(mesh_plan.summary.status, poly_plan.summary.status);
  EXPECT_EQ(mesh_plan.summary.status, SolverStatus::kConverged);
  EXPECT_LE(mesh_plan.summary.max_violation, 0.01);

  // the model: the footprint collides (hidden), the mesh is shown and collides with nothing
  const MjModelPtr m = LoadModelFromString(BuildMjcf(mesh_s));
  const int env = RequireId(m.get(), mjOBJ_GEOM, "environment");
  EXPECT_EQ(m->geom_contype[env], 0);
  EXPECT_EQ(m->geom_conaffinity[env], 0);
  const VehicleLayout layout = MakeVehicleLayout(mesh_s);
  ASSERT_EQ(layout.obstacle_geoms.size(), 1u);
  for (const std::string& g : layout.obstacle_geoms[0]) {
    EXPECT_EQ(m->geom_group[RequireId(m.get(), mjOBJ_GEOM, g)], 3);
  }

  ReplayOptions opt;
  opt.compare_open_loop = false;
  const ReplayReport r = Replay(mesh_s, mesh_plan, opt);
  const ReplayReport p = Replay(poly_s, poly_plan, opt);
  std::printf("mesh twin: %s, %d collisions; polygon twin: %s, %d collisions\n",
              r.Verdict().c_str(), r.collisions.count, p.Verdict().c_str(), p.collisions.count);
  EXPECT_EQ(r.feasible, p.feasible);
  EXPECT_TRUE(r.feasible) << r.Verdict();
  EXPECT_EQ(r.collisions.count, 0);
}

TEST(MeshScenarioTest, VehicleMeshesAreVisualOnly) {
  testing::TempDir dir;
  testing::WriteObj(testing::DockMesh(12), (dir.path() / "body.obj").string());
  std::string text = ReadTextFile(ScenarioPath("tt-dock-collision"));
  text.replace(text.find("    track: 18\n"), 14, "    track: 18\n    mesh: body.obj\n");
  text.replace(text.find("      body_length: 47\n"), 22,
               "      body_length: 47\n      mesh: body.obj\n");
  const Scenario s = LoadScenario(dir.Write("v.yaml", text));
  const MjModelPtr m = LoadModelFromString(BuildMjcf(s));
  for (const char* name : {"tractor_visual", "trailer1_visual"}) {
    const int g = RequireId(m.get(), mjOBJ_GEOM, name);
    EXPECT_EQ(m->geom_contype[g], 0);
    EXPECT_EQ(m->geom_conaffinity[g], 0);
  }
}

TEST(MeshScenarioTest, BadMeshesAreOneInputError) {
  testing::TempDir dir;
  testing::WriteObj(testing::DockMesh(12), (dir.path() / "dock.obj").string());
  dir.Write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  dir.Write("garbage.stl", "not a mesh");
  dir.Write("empty.ply", "");
  const struct {
    std::string environment, expected;
  } cases[] = {
      {"{mesh: missing.obj}", "environment.mesh: no such file"},
      {"{mesh: garbage.stl}", "environment.mesh: " + (dir.path() / "garbage.stl").string()},
      {"{mesh: empty.ply}", "empty file"},
      {"{mesh: flat.obj}", "degenerate geometry"},
      {"{mesh: dock.obj, scale: 200}", "larger than the limit"},
      {"{mesh: dock.obj, scale: 0}", "environment.scale: expected a positive number"},
      {"{mesh: dock.obj, up: w}", "environment.up: expected x, y, z, -x, -y or -z"},
      {"{mesh: dock.obj, colour: red}", "environment.colour: unknown key"},
      {"{scale: 1}", "environment.mesh: missing required key"},
  };
  for (const auto& c : cases) {
    const std::string path = MeshTwin(dir, c.environment);
    try {
      LoadScenario(path);
      ADD_FAILURE() << "no error for " << c.environment;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(c.expected), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace pathwarp
