// What the MJCF builder (mjcf_builder.cc) and the vehicle layout
// (vehicle_layout.cc) share. Private to pathwarp_sim.
#ifndef PATHWARP_SIM_SRC_MJCF_WORLD_H_
#define PATHWARP_SIM_SRC_MJCF_WORLD_H_

#include <cstddef>
#include <string>
#include <vector>

#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/sim/mesh_import.h"
#include "pathwarp/sim/mjcf_builder.h"

namespace pathwarp {
namespace internal {

// the obstacles of the generated model: the scenario's, then the
// environment mesh's footprint unless it already ends s.obstacles (as
// LoadScenario appends it); `environment_from` is the index of the first
// obstacle from the environment mesh
struct World {
  std::vector<Polygon> obstacles;
  size_t environment_from = 0;
  std::vector<std::vector<Polygon>> parts;  // convex parts of each obstacle (file units)
  TriangleMesh environment;                 // empty without an environment mesh
};

// The scenario's world; std::invalid_argument naming the key for an
// environment mesh that cannot be read or an obstacle that cannot be
// decomposed.
World MakeWorld(const Scenario& s);

// The vehicle's SI layout and the obstacles' geom names (MakeVehicleLayout);
// std::invalid_argument naming the key for bad geometry or options.
VehicleLayout BuildLayout(const Scenario& s, const MjcfOptions& opt, const World& world);

// a number in the generated XML and in the builder's messages: 10
// significant digits (sub-micrometre for the lengths used here), 0 for -0
std::string MjcfNumber(double v);

}  // namespace internal
}  // namespace pathwarp

#endif  // PATHWARP_SIM_SRC_MJCF_WORLD_H_
