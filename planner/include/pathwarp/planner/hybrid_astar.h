// Global search for a seed path: Hybrid A* (Dolgov et al. 2010) over the full
// state of a car with trailers (x, y, heading, trailer headings, trailer
// wheel angles), its motion primitives integrated with the planner's own
// kinematic model (TractorTrailerModel): forward and backward arcs of a fixed
// rear-axle length at a few steering angles (and trailer wheel angles for
// steerable trailers), steering and trailer-steering limits respected by
// construction, jackknife limits and collisions checked along every arc
// (exact body rectangles, inflated by a clearance, against the obstacles'
// convex parts, after a quick accept through an ObstacleGrid).
//
// Lattice: cells of (x, y, tractor heading, every hitch angle[, trailer wheel
// angle]); a cell keeps the cheapest state that reached it. Heuristic: the
// larger of the obstacle-free Reeds-Shepp lengths of the tractor and of the
// last trailer's axle to their goal poses and the 2-D grid distance around
// the obstacles, times a weight.
// Analytic expansion: from time to time, the Reeds-Shepp path of the tractor
// to its goal pose is driven (trailers following); it ends the search when it
// is collision-free and ends within the goal tolerance (for a car alone it
// reaches the goal exactly).
//
// The result need not reach the goal exactly: it is a seed that the
// path-space Newton iteration refines (seed_fit.h turns it into Fourier
// coefficients). Everything is allocated when the search is constructed; the
// expansion loop allocates nothing.
#ifndef PATHWARP_PLANNER_HYBRID_ASTAR_H_
#define PATHWARP_PLANNER_HYBRID_ASTAR_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "pathwarp/planner/obstacle_grid.h"
#include "pathwarp/planner/reeds_shepp.h"
#include "pathwarp/planner/scenario.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp {

struct HybridAStarOptions {
  // lattice, per tractor width (scenario units follow the vehicle's size)
  double cell_per_width = 0.25;     // x-y cell edge
  int heading_bins = 72;            // over 2 pi, tractor heading and every hitch angle
  int steering_values = 5;          // odd, >= 3: symmetric about 0, outermost at the limit
  int trailer_steering_values = 3;  // odd, >= 1, likewise for steerable trailers
  double step_per_width = 0.4;      // rear-axle arc length of one primitive
  int substeps = 2;                 // RK4 steps (and collision checks) per primitive
  // costs: arc length times (1, reverse_cost), plus per direction change
  // switch_per_width * width, plus per change of steering value
  // steering_change_per_width * width, plus steering_cost * |phi| / phi_max per length
  double reverse_cost = 1.2;
  double switch_per_width = 2.0;
  double steering_change_per_width = 0.1;
  double steering_cost = 0.05;
  double heuristic_weight = 2.0;
  // the bodies are inflated by this (per width) in the collision check, and
  // the angle limits backed off by limit_backoff (rad), leaving room for
  // the refinement
  double clearance_per_width = 0.08;
  double limit_backoff = 0.06;
  // the search ends when every heading is within goal_angle_tolerance (rad)
  // and the tractor's axle within goal_position_per_width * width of the goal
  double goal_position_per_width = 0.5;
  double goal_angle_tolerance = 0.2;
  // analytic expansion every `expansion_interval` expansions (0: never)
  int expansion_interval = 10;
  int max_expansions = 100000;
  double time_limit_s = 10;

  // true when every field is in range; otherwise false, with "key: expected
  // X, got Y" in *error when not null (pathwarp/planner/is_valid.h).
  bool IsValid(std::string* error = nullptr) const;
};

// One piece of the found path: constant direction and wheel angles.
struct SearchSegment {
  int direction = 1;                         // +1 forward, -1 backward
  double steering = 0;                       // phi (rad)
  std::array<double, 4> trailer_steering{};  // alpha per steerable trailer (rad)
  double length = 0;                         // rear-axle arc length, scenario units (> 0)
};

struct HybridAStarResult {
  bool found = false;
  std::string message;  // why nothing was found, or a one-line summary
  int expansions = 0;
  int generated = 0;
  double time_ms = 0;
  std::vector<SearchSegment> segments;  // consecutive equal pieces merged
  Eigen::MatrixXd states;               // n x k: the states at the ends of the primitives
  double length = 0;                    // total arc length
  int cusps = 0;                        // direction changes
  double end_error = 0;                 // max |x_end - goal| (headings wrapped)
};

class HybridAStar {
 public:
  // `scenario` and `model` must outlive the search. Builds the obstacle grid,
  // the 2-D goal-distance heuristic and every buffer. Throws
  // std::invalid_argument when options.IsValid() fails or the vehicle has
  // more than 4 steerable trailers.
  HybridAStar(const Scenario& scenario, const TractorTrailerModel& model,
              HybridAStarOptions options = {});

  // Runs the search from scenario.start to scenario.goal. Const: each call
  // starts afresh (the buffers are reset, not reallocated). Not thread-safe
  // on one object; use one object per thread.
  HybridAStarResult Search();

  const ObstacleGrid& grid() const { return grid_; }

 private:
  struct Primitive {
    int direction;
    double steering;
    std::array<double, 4> trailer_steering;
    int steering_index;  // into the steering values (for the change cost)
  };

  // Integrates one primitive from `x` into `out` (n), checking limits and
  // collisions at every substep; false when it hits something.
  bool Drive(const Eigen::VectorXd& x, const Primitive& p, double length,
             Eigen::VectorXd& out) const;
  bool StateValid(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  double Heuristic(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  bool AtGoal(const Eigen::Ref<const Eigen::VectorXd>& x, double* error) const;
  std::uint64_t Key(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  // tries the Reeds-Shepp path from node `node`; on success appends its
  // primitives to expansion_ and returns true
  bool AnalyticExpansion(int node);

  // construction stages: the primitives, the inflated bodies, the obstacle
  // grid with its heuristic, the buffers for the node budget
  void MakePrimitives();
  void MakeBodies();
  void MakeGrid();
  void AllocateBuffers();
  // search stages: empty the last search's table and heap; the start as
  // node 0; the children of `node` (false when the node pool is full); the
  // path to `goal_node` into *result
  void ResetSearch();
  void AddStartNode();
  bool ExpandNode(int node, HybridAStarResult* result);
  void TracePath(int goal_node, HybridAStarResult* result);
  // node i's state (n), its table slot, a cost on the cost grid, and a push
  // onto the open heap
  Eigen::Map<Eigen::VectorXd> NodeState(int i);
  std::uint64_t FindSlot(std::uint64_t key) const;
  double Quantize(double c) const;
  void Push(double f, int node);

  const Scenario* scenario_;
  const TractorTrailerModel* model_;
  HybridAStarOptions options_;
  int n_ = 0;
  double width_ = 1, cell_ = 1, step_ = 1, clearance_ = 0, radius_ = 1;
  double steering_max_ = 0.5, jackknife_max_ = 0, trailer_steering_max_ = 0;
  double goal_position_tol_ = 1;
  Pose2 last_goal_{};  // the last trailer's axle pose at the goal
  std::vector<Primitive> primitives_;
  ObstacleGrid grid_;
  // obstacles as convex parts with their bounding boxes
  std::vector<Polygon> parts_;
  std::vector<Eigen::AlignedBox2d> part_boxes_;
  // body rectangles (inflated) and circumradii about their centres
  struct Body {
    double rear, front, half_width, centre, radius;
  };
  std::vector<Body> bodies_;

  // Zero-filled storage from calloc: large blocks come from the kernel as
  // untouched zero pages, so a pool sized for the node budget costs only
  // the pages a search really uses (no memset at construction).
  template <class T>
  class ZeroArray {
   public:
    void Allocate(size_t n);
    T& operator[](size_t i) { return data_.get()[i]; }
    const T& operator[](size_t i) const { return data_.get()[i]; }
    size_t size() const { return size_; }

   private:
    struct Free {
      void operator()(T* p) const { std::free(p); }
    };
    std::unique_ptr<T, Free> data_;
    size_t size_ = 0;
  };

  // node pool (structure of arrays)
  ZeroArray<double> node_state_;  // n per node
  ZeroArray<double> node_g_;
  ZeroArray<int> node_parent_;
  ZeroArray<int> node_primitive_;
  ZeroArray<char> node_closed_;
  ZeroArray<std::uint64_t> node_key_;
  int capacity_ = 0;    // nodes
  int last_count_ = 0;  // nodes of the last search (their table slots to clear)
  // open addressing table key -> node + 1 (0: empty)
  ZeroArray<std::uint64_t> table_key_;
  ZeroArray<int> table_node_;
  std::uint64_t table_mask_ = 0;
  // binary heap of (f, node)
  std::vector<std::pair<double, int>> heap_;
  // scratch
  mutable Eigen::VectorXd x_, xs_, k1_, k2_, k3_, k4_, u_, child_;
  mutable Polygon rect_;
  std::vector<std::pair<Primitive, double>> expansion_;  // analytic expansion's pieces
};

}  // namespace pathwarp

#endif  // PATHWARP_PLANNER_HYBRID_ASTAR_H_
