// The contact filter that LoadModelFromString installs (ExactBoxContactFilter,
// sim/src/mujoco_model.cc): it must find exactly MuJoCo's own contacts, only
// with fewer narrow-phase calls, and the one assumption it makes about the
// compiled model (a mesh geom's size bounds its vertices) must hold.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "mujoco_fixture.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mjcf_builder.h"
#include "pathwarp/sim/mujoco_model.h"
#include "pathwarp/sim/replay.h"
#include "pathwarp/tools/plan_chain.h"
#include "pathwarp/tools/scenario_loader.h"

namespace pathwarp {
namespace {

using testing::MuJoCoTest;

// tumbling primitives and meshes over a plane, a long wall and a rotated
// prism: every pair type the filter handles, near misses and real contacts
constexpr char kPile[] = R"(
<mujoco>
  <option timestep="0.002"/>
  <asset>
    <mesh name="prism" vertex="0 0 0  1.5 0.2 0  0.3 0.9 0  0 0 0.4  1.5 0.2 0.4  0.3 0.9 0.4"/>
    <mesh name="wedge" vertex="-0.1 -0.1 -0.1  0.2 -0.1 -0.1  -0.1 0.15 -0.1  -0.1 -0.1 0.12"/>
  </asset>
  <worldbody>
    <geom name="ground" type="plane" size="5 5 0.1"/>
    <geom name="wall" type="box" pos="0 -0.6 0.2" size="2.5 0.05 0.2" euler="0 0 0.3"/>
    <geom name="block" type="mesh" mesh="prism" pos="0.4 0.3 0" euler="0 0 0.7"/>
    <body pos="-0.5 -0.3 0.5"><freejoint/><geom type="box" size="0.1 0.05 0.08"/></body>
    <body pos="0.2 -0.4 0.7"><freejoint/><geom type="ellipsoid" size="0.1 0.03 0.1"/></body>
    <body pos="0.6 0.5 0.9"><freejoint/><geom type="capsule" size="0.04 0.1"/></body>
    <body pos="-0.2 0.1 1.1"><freejoint/><geom type="cylinder" size="0.06 0.05"/></body>
    <body pos="0.9 0.2 1.3"><freejoint/><geom type="sphere" size="0.07"/></body>
    <body pos="0.3 0.6 1.5"><freejoint/><geom type="mesh" mesh="wedge"/></body>
    <body pos="-0.9 -0.45 0.6"><freejoint/><geom type="box" size="0.3 0.02 0.02"/></body>
  </worldbody>
</mujoco>)";

// initial velocities that send the bodies sideways into the wall and block
void Throw(const mjModel* m, mjData* d) {
  for (int j = 0; j < m->njnt; ++j) {
    const int v = m->jnt_dofadr[j];
    d->qvel[v] = 0.8 * std::sin(1.7 * j);
    d->qvel[v + 1] = -0.9 + 0.4 * std::cos(2.3 * j);
    d->qvel[v + 3] = 3 * std::sin(0.9 * j + 0.5);
    d->qvel[v + 4] = 2 * std::cos(1.1 * j);
  }
}

struct Counted {
  int calls = 0, rejected = 0;
};
Counted counted;
int CountingFilter(const mjModel* m, mjData* d, int g1, int g2) {
  ++counted.calls;
  const int r = ExactBoxContactFilter(m, d, g1, g2);
  counted.rejected += r;
  return r;
}

TEST_F(MuJoCoTest, FilterFindsMuJoCosOwnContactsBitForBit) {
  MjModelPtr m = LoadModelFromString(kPile);
  MjDataPtr plain = MakeData(m.get()), filtered = MakeData(m.get());
  Throw(m.get(), plain.get());
  Throw(m.get(), filtered.get());
  int contacts = 0;
  for (int step = 0; step < 1500; ++step) {
    mjcb_contactfilter = nullptr;  // MuJoCo's built-in filter
    mj_step(m.get(), plain.get());
    mjcb_contactfilter = CountingFilter;
    mj_step(m.get(), filtered.get());
    ASSERT_EQ(plain->ncon, filtered->ncon) << "step " << step;
    for (int c = 0; c < plain->ncon; ++c) {
      ASSERT_EQ(plain->contact[c].geom1, filtered->contact[c].geom1) << "step " << step;
      ASSERT_EQ(plain->contact[c].geom2, filtered->contact[c].geom2) << "step " << step;
    }
    ASSERT_EQ(0, std::memcmp(plain->qpos, filtered->qpos, sizeof(mjtNum) * m->nq))
        << "step " << step;
    contacts += plain->ncon;
  }
  mjcb_contactfilter = ExactBoxContactFilter;
  EXPECT_GT(contacts, 1500);  // the pile really touches
  // and the filter did cull pairs that MuJoCo's bounding spheres let through
  EXPECT_GT(counted.rejected, 0);
  EXPECT_LT(counted.rejected, counted.calls);
}

// a replay that hits the dock (tt-dock-limits: 93 contact episodes) measures
// the same with the filter as with MuJoCo's built-in one
TEST(ContactFilter, ReplayIntoTheDockMeasuresTheSame) {
  Scenario s;
  const Plan plan =
      PlanScenarioFile(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-limits.yaml", &s);
  ReplayOptions options;
  options.compare_open_loop = false;
  InstallContactFilter();
  const ReplayReport with = Replay(s, plan, options);
  mjcb_contactfilter = nullptr;
  const ReplayReport without = Replay(s, plan, options);
  mjcb_contactfilter = ExactBoxContactFilter;
  EXPECT_GT(without.collisions.count, 0);
  EXPECT_EQ(with.collisions.count, without.collisions.count);
  EXPECT_EQ(with.collisions.steps_in_contact, without.collisions.steps_in_contact);
  EXPECT_EQ(with.collisions.max_penetration_m, without.collisions.max_penetration_m);
  EXPECT_EQ(with.tracking.max_position_error_m, without.tracking.max_position_error_m);
  EXPECT_EQ(with.slip.max_lateral_mps, without.slip.max_lateral_mps);
  EXPECT_EQ(with.duration_s, without.duration_s);
  EXPECT_EQ(with.Verdict(), without.Verdict());
  ASSERT_EQ(with.checks.size(), without.checks.size());
  for (size_t i = 0; i < with.checks.size(); ++i) {
    EXPECT_EQ(with.checks[i].value, without.checks[i].value) << with.checks[i].name;
  }
}

TEST(ContactFilter, RejectsANearMissTheBoundingSpheresKeep) {
  // a small sphere 5 cm beside the middle of a 4 m wall: the spheres overlap
  MjModelPtr m = LoadModelFromString(R"(
<mujoco><worldbody>
  <geom name="wall" type="box" size="2 0.05 0.2" pos="0 0 0.2"/>
  <body pos="0 0.2 0.2"><freejoint/><geom name="ball" type="sphere" size="0.1"/></body>
  <body pos="0 0.14 0.6"><freejoint/><geom name="touching" type="sphere" size="0.1"/></body>
</worldbody></mujoco>)");
  MjDataPtr d = MakeData(m.get());
  mj_forward(m.get(), d.get());
  const int wall = RequireId(m.get(), mjOBJ_GEOM, "wall");
  const int ball = RequireId(m.get(), mjOBJ_GEOM, "ball");
  EXPECT_LT(std::abs(d->geom_xpos[3 * ball + 1]), m->geom_rbound[wall] + m->geom_rbound[ball]);
  EXPECT_EQ(ExactBoxContactFilter(m.get(), d.get(), wall, ball), 1);
  EXPECT_EQ(ExactBoxContactFilter(m.get(), d.get(), ball, wall), 1);
  // overlapping boxes (the second sphere reaches into the wall) are kept
  d->qpos[7 + 2] = 0.2;  // second body down to the wall's height
  mj_forward(m.get(), d.get());
  const int touching = RequireId(m.get(), mjOBJ_GEOM, "touching");
  EXPECT_EQ(ExactBoxContactFilter(m.get(), d.get(), wall, touching), 0);
  EXPECT_GT(d->ncon, 0);
}

TEST(ContactFilter, RejectsABoxAboveThePlaneKeepsOneOnIt) {
  MjModelPtr m = LoadModelFromString(R"(
<mujoco><compiler angle="radian"/><worldbody>
  <geom name="ground" type="plane" size="1 1 0.1"/>
  <body pos="0 0 0.09" euler="0.3 0.2 0"><freejoint/><geom name="above" type="box" size="0.1 0.05 0.02"/></body>
  <body pos="1 0 0.04" euler="0.3 0.2 0"><freejoint/><geom name="on" type="box" size="0.1 0.05 0.02"/></body>
</worldbody></mujoco>)");
  MjDataPtr d = MakeData(m.get());
  mjcb_contactfilter = nullptr;  // MuJoCo's own verdict first
  mj_forward(m.get(), d.get());
  mjcb_contactfilter = ExactBoxContactFilter;
  const int ground = RequireId(m.get(), mjOBJ_GEOM, "ground");
  const int above = RequireId(m.get(), mjOBJ_GEOM, "above");
  const int on = RequireId(m.get(), mjOBJ_GEOM, "on");
  ASSERT_GT(d->ncon, 0);
  for (int c = 0; c < d->ncon; ++c) {
    ASSERT_TRUE(d->contact[c].geom1 == on || d->contact[c].geom2 == on);
  }
  // the bounding sphere reaches the plane, the tilted box does not
  EXPECT_LT(d->geom_xpos[3 * above + 2], m->geom_rbound[above]);
  EXPECT_EQ(ExactBoxContactFilter(m.get(), d.get(), ground, above), 1);
  EXPECT_EQ(ExactBoxContactFilter(m.get(), d.get(), above, ground), 1);
  EXPECT_EQ(ExactBoxContactFilter(m.get(), d.get(), ground, on), 0);
}

TEST(ContactFilter, MeshGeomSizeBoundsItsVertices) {
  // the dock of tt-dock-collision (convex parts as meshes) and the pile's meshes
  const Scenario s =
      LoadScenario(std::string(PATHWARP_SOURCE_DIR) + "/scenarios/tt-dock-collision.yaml");
  for (const std::string& xml : {BuildMjcf(s), std::string(kPile)}) {
    MjModelPtr m = LoadModelFromString(xml);
    int meshes = 0;
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_type[g] != mjGEOM_MESH || m->geom_dataid[g] < 0) continue;
      ++meshes;
      const int mesh = m->geom_dataid[g];
      for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
        for (int k = 0; k < 3; ++k) {
          EXPECT_LE(std::abs(m->mesh_vert[3 * (m->mesh_vertadr[mesh] + v) + k]),
                    m->geom_size[3 * g + k] * (1 + 1e-6))
              << "geom " << g << " vertex " << v << " axis " << k;
        }
      }
    }
    EXPECT_GE(meshes, 2);
  }
}

TEST(ContactFilter, LoadingAModelInstallsIt) {
  LoadModelFromString("<mujoco><worldbody><geom size=\"1\"/></worldbody></mujoco>");
  EXPECT_EQ(mjcb_contactfilter, &ExactBoxContactFilter);
}

}  // namespace
}  // namespace pathwarp
