#include "figure_plan.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pathwarp/planner/body_geometry.h"
#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/polygon.h"
#include "pathwarp/planner/solver.h"
#include "pathwarp/planner/vehicle_model.h"

namespace pathwarp::figure {
namespace {

// the body outlines at every path point (for the swept area, into *swept) and
// the traces of the axle midpoints
void ComputeOutlinesAndTraces(const TractorTrailerModel& model,
                              const std::vector<BodyRectangle>& rects, const Plan& plan,
                              PathFigureData* d, Eigen::AlignedBox2d* swept) {
  const int rows = static_cast<int>(plan.states.rows());
  d->outlines.resize(rows);
  d->traces.resize(d->num_bodies);
  Eigen::VectorXd x(model.num_states());
  for (int i = 0; i < rows; ++i) {
    x = plan.states.row(i).transpose();
    const bool finite = x.allFinite();
    d->outlines[i].resize(d->num_bodies);
    for (int b = 0; b < d->num_bodies && finite; ++b) {
      Polygon p = BodyOutline(model, rects[b], x, b);
      if (!AllFinite(p)) continue;
      for (const Eigen::Vector2d& q : p) swept->extend(q);
      d->outlines[i][b] = std::move(p);
      Eigen::Vector2d p_W;
      double heading = 0;
      model.BodyPose(x, b, &p_W, &heading);
      if (p_W.allFinite()) d->traces[b].push_back(p_W);
    }
  }
}

// the feasibility-only plan's axle-midpoint traces, when it is there
void ComputeFeasibleTraces(const TractorTrailerModel& model, const Plan& plan, PathFigureData* d,
                           Eigen::AlignedBox2d* swept) {
  const int n = model.num_states();
  if (plan.feasible_states.rows() == 0 || plan.feasible_states.cols() != n) return;
  d->feasible_traces.resize(d->num_bodies);
  Eigen::VectorXd x(n);
  for (int i = 0; i < plan.feasible_states.rows(); ++i) {
    x = plan.feasible_states.row(i).transpose();
    for (int b = 0; b < d->num_bodies && x.allFinite(); ++b) {
      Eigen::Vector2d p_W;
      double heading = 0;
      model.BodyPose(x, b, &p_W, &heading);
      if (!p_W.allFinite()) continue;
      swept->extend(p_W);
      d->feasible_traces[b].push_back(p_W);
    }
  }
}

// direction arrows at every other outline, from central differences of the
// tractor's axle midpoint; none where it stands still
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> ComputeArrows(
    const Plan& plan, const FigureOptions& options) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> arrows;
  const int rows = static_cast<int>(plan.states.rows());
  const int arrow_interval = std::max(2, options.outline_interval * 2);
  for (int i = arrow_interval / 2; i + 1 < rows; i += arrow_interval) {
    const Eigen::Vector2d a = plan.states.block<1, 2>(i - 1, 0).transpose();
    const Eigen::Vector2d b = plan.states.block<1, 2>(i + 1, 0).transpose();
    const Eigen::Vector2d p = plan.states.block<1, 2>(i, 0).transpose();
    const Eigen::Vector2d direction = b - a;
    if (!direction.allFinite() || !p.allFinite() || direction.norm() < 1e-9) continue;
    arrows.emplace_back(p, direction.normalized());
  }
  return arrows;
}

// the start and goal poses' outlines
void ComputeStartAndGoal(const TractorTrailerModel& model, const std::vector<BodyRectangle>& rects,
                         const Scenario& scenario, PathFigureData* d, Eigen::AlignedBox2d* swept) {
  for (int b = 0; b < d->num_bodies; ++b) {
    d->start.push_back(BodyOutline(model, rects[b], scenario.start, b));
    d->goal.push_back(BodyOutline(model, rects[b], scenario.goal, b));
    for (const Polygon* p : {&d->start.back(), &d->goal.back()}) {
      if (!AllFinite(*p)) continue;
      for (const Eigen::Vector2d& q : *p) swept->extend(q);
    }
  }
}

// the vehicle's length: its extent when straight (1 when that is not positive)
double VehicleLength(const TractorTrailerModel& model, const std::vector<BodyRectangle>& rects) {
  Eigen::AlignedBox2d straight;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.num_states());
  for (int b = 0; b < model.num_bodies(); ++b) {
    for (const Eigen::Vector2d& q : BodyOutline(model, rects[b], zero, b)) straight.extend(q);
  }
  double length = straight.isEmpty() ? 1.0 : straight.sizes().maxCoeff();
  if (!(length > 0) || !std::isfinite(length)) length = 1.0;
  return length;
}

// the swept area, the obstacles within one vehicle length of it, and a margin
Eigen::AlignedBox2d FrameAround(const Eigen::AlignedBox2d& swept, double length,
                                const std::vector<Polygon>& obstacles) {
  Eigen::AlignedBox2d near = swept;
  near.min().array() -= length;
  near.max().array() += length;
  Eigen::AlignedBox2d frame = swept;
  for (const Polygon& obstacle : obstacles) {
    const Eigen::AlignedBox2d box = BoundingBox(obstacle).intersection(near);
    if (!box.isEmpty()) frame.extend(box);
  }
  const double margin = std::max(0.04 * frame.sizes().maxCoeff(), 0.15 * length);
  frame.min().array() -= margin;
  frame.max().array() += margin;
  return frame;
}

}  // namespace

void CheckInput(const Scenario& scenario, const Plan& plan, const FigureOptions& options) {
  if (std::string problem; !options.IsValid(&problem))
    throw std::invalid_argument("figure options: " + problem);
  const int n = scenario.vehicle.num_states();
  auto shape = [](const Eigen::MatrixXd& m) {
    return std::to_string(m.rows()) + " x " + std::to_string(m.cols());
  };
  if (plan.t.size() < 1) throw std::invalid_argument("figures: the plan has no path points");
  if (plan.states.rows() != plan.t.size() || plan.states.cols() != n) {
    throw std::invalid_argument("figures: plan.states: expected " + std::to_string(plan.t.size()) +
                                " x " + std::to_string(n) + ", got " + shape(plan.states));
  }
  if (scenario.start.size() != n) {
    throw std::invalid_argument("figures: scenario.start: expected " + std::to_string(n) +
                                " states, got " + std::to_string(scenario.start.size()));
  }
  if (scenario.goal.size() != n) {
    throw std::invalid_argument("figures: scenario.goal: expected " + std::to_string(n) +
                                " states, got " + std::to_string(scenario.goal.size()));
  }
}

std::string ScenarioName(const Scenario& scenario, const Plan& plan) {
  if (!scenario.name.empty()) return scenario.name;
  if (!plan.scenario.empty()) return plan.scenario;
  return "plan";
}

std::string StatusLine(const Scenario& scenario, const Plan& plan) {
  const SolverSummary& s = plan.summary;
  return std::string(SolverStatusName(s.status)) + ", " + std::to_string(s.iterations) +
         (s.iterations == 1 ? " iteration" : " iterations") + ", end-point error " +
         FormatNumber(s.end_point_error, "%.3g") + ", max violation " +
         FormatNumber(s.max_violation, "%.3g") + " (" + LengthUnitName(scenario.units) + ")";
}

bool AllFinite(const Polygon& p) {
  for (const Eigen::Vector2d& q : p) {
    if (!q.allFinite()) return false;
  }
  return !p.empty();
}

PathFigureData ComputePathData(const Scenario& scenario, const Plan& plan,
                               const FigureOptions& options) {
  const TractorTrailerModel model(scenario.vehicle);
  const std::vector<BodyRectangle> rects = BodyRectangles(scenario.vehicle);
  const int rows = static_cast<int>(plan.states.rows());
  PathFigureData d;
  d.num_bodies = model.num_bodies();

  // outlines, traces and the swept area they cover
  Eigen::AlignedBox2d swept;
  ComputeOutlinesAndTraces(model, rects, plan, &d, &swept);
  ComputeFeasibleTraces(model, plan, &d, &swept);

  // outlines at every outline_interval-th point and the last
  for (int i = 0; i < rows; i += options.outline_interval) d.outline_rows.push_back(i);
  if (d.outline_rows.back() != rows - 1) d.outline_rows.push_back(rows - 1);

  d.arrows = ComputeArrows(plan, options);
  ComputeStartAndGoal(model, rects, scenario, &d, &swept);

  // the frame: the swept area and the obstacles near it
  const double length = VehicleLength(model, rects);
  if (swept.isEmpty()) swept.extend(Eigen::Vector2d::Zero());
  d.frame = FrameAround(swept, length, scenario.obstacles);
  return d;
}

}  // namespace pathwarp::figure
