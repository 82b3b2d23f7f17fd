#include "pathwarp/tools/report_io.h"

#ifdef PATHWARP_HAVE_SIM

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "json_number.h"
#include "pathwarp/tools/atomic_file.h"

namespace pathwarp {
namespace {

using Json = nlohmann::ordered_json;

Json Numbers(const std::vector<double>& values) {
  Json a = Json::array();
  for (double v : values) a.push_back(JsonNumber(v));
  return a;
}

Json TrackingJson(const TrackingFigures& t) {
  Json j;
  j["max_position_error_m"] = JsonNumber(t.max_position_error_m);
  j["rms_position_error_m"] = JsonNumber(t.rms_position_error_m);
  j["max_heading_error_deg"] = JsonNumber(t.max_heading_error_deg);
  j["max_hitch_error_deg"] = JsonNumber(t.max_hitch_error_deg);
  j["max_trailer_heading_error_deg"] = JsonNumber(t.max_trailer_heading_error_deg);
  j["final_position_error_m"] = JsonNumber(t.final_position_error_m);
  j["final_heading_error_deg"] = JsonNumber(t.final_heading_error_deg);
  j["max_axle_position_error_m"] = Numbers(t.max_axle_position_error_m);
  j["final_axle_position_error_m"] = Numbers(t.final_axle_position_error_m);
  j["final_body_heading_error_deg"] = Numbers(t.final_body_heading_error_deg);
  j["goal_position_error_m"] = JsonNumber(t.goal_position_error_m);
  j["goal_heading_error_deg"] = JsonNumber(t.goal_heading_error_deg);
  return j;
}

Json SlipJson(const SlipFigures& s) {
  Json j;
  j["max_lateral_mps"] = JsonNumber(s.max_lateral_mps);
  j["max_longitudinal_mps"] = JsonNumber(s.max_longitudinal_mps);
  j["worst_wheel"] = s.worst_wheel;
  j["max_cross_check_difference_mps"] = JsonNumber(s.max_cross_check_difference_mps);
  Json wheels = Json::array();
  for (size_t i = 0; i < s.wheels.size(); ++i) {
    Json w;
    w["name"] = s.wheels[i];
    w["max_slip_mps"] = JsonNumber(i < s.max_slip_mps.size() ? s.max_slip_mps[i] : NAN);
    w["off_ground_s"] = JsonNumber(i < s.off_ground_s.size() ? s.off_ground_s[i] : NAN);
    wheels.push_back(w);
  }
  j["wheels"] = wheels;
  return j;
}

Json CollisionsJson(const CollisionFigures& c) {
  Json collisions;
  collisions["count"] = c.count;
  collisions["first_time_s"] = JsonNumber(c.first_time_s);
  collisions["max_penetration_m"] = JsonNumber(c.max_penetration_m);
  collisions["steps_in_contact"] = c.steps_in_contact;
  Json pairs = Json::array();
  for (const CollisionPair& p : c.pairs) {
    Json pair;
    pair["vehicle_geom"] = p.vehicle_geom;
    pair["obstacle_geom"] = p.obstacle_geom;
    pair["first_time_s"] = JsonNumber(p.first_time_s);
    pair["max_penetration_m"] = JsonNumber(p.max_penetration_m);
    pairs.push_back(pair);
  }
  collisions["pairs"] = pairs;
  collisions["ground_contact_steps"] = c.ground_contact_steps;
  collisions["ground_contact_geoms"] = c.ground_contact_geoms;
  return collisions;
}

Json LimitsJson(const LimitFigures& l) {
  Json limits;
  limits["max_steering_deg"] = JsonNumber(l.max_steering_deg);
  limits["max_jackknife_deg"] = JsonNumber(l.max_jackknife_deg);
  limits["max_wheel_steer_deg"] = JsonNumber(l.max_wheel_steer_deg);
  limits["max_commanded_wheel_steer_deg"] = JsonNumber(l.max_commanded_wheel_steer_deg);
  limits["steer_range_deg"] = JsonNumber(l.steer_range_deg);
  limits["hitch_range_deg"] = JsonNumber(l.hitch_range_deg);
  limits["steer_limit_active_s"] = JsonNumber(l.steer_limit_active_s);
  limits["hitch_limit_active_s"] = JsonNumber(l.hitch_limit_active_s);
  return limits;
}

// clearance_monitor.h: null without obstacles
Json ClearanceJson(const ClearanceFigures& cl) {
  Json clearance;
  clearance["min_m"] = JsonNumber(cl.min_m);
  clearance["body"] = cl.min_m ? Json(cl.body) : Json(nullptr);
  clearance["obstacle"] = cl.min_m ? Json(cl.obstacle) : Json(nullptr);
  clearance["time_s"] = cl.min_m ? JsonNumber(cl.time_s) : Json(nullptr);
  return clearance;
}

Json ChecksJson(const std::vector<ReplayCheck>& checks) {
  Json list = Json::array();
  for (const ReplayCheck& check : checks) {
    Json cj;
    cj["name"] = check.name;
    cj["passed"] = check.passed;
    cj["value"] = JsonNumber(check.value);
    cj["threshold"] = JsonNumber(check.threshold);
    if (!check.message.empty()) cj["message"] = check.message;
    list.push_back(cj);
  }
  return list;
}

Json OpenLoopJson(const OpenLoopFigures& o) {
  Json open;
  open["feasible"] = o.feasible;
  open["max_position_error_m"] = JsonNumber(o.tracking.max_position_error_m);
  open["rms_position_error_m"] = JsonNumber(o.tracking.rms_position_error_m);
  open["max_heading_error_deg"] = JsonNumber(o.tracking.max_heading_error_deg);
  open["final_position_error_m"] = JsonNumber(o.tracking.final_position_error_m);
  open["final_heading_error_deg"] = JsonNumber(o.tracking.final_heading_error_deg);
  open["max_slip_mps"] = JsonNumber(std::max(o.slip.max_lateral_mps, o.slip.max_longitudinal_mps));
  return open;
}

}  // namespace

std::string ReportToJson(const ReplayReport& r, const std::string& plan_path,
                         const std::string& scenario_file) {
  Json j;
  j["format"] = kReportFormat;
  j["plan"] = plan_path;
  j["scenario_file"] = scenario_file;
  j["controller"] = r.controller;
  j["duration_s"] = JsonNumber(r.duration_s);
  j["plan_duration_s"] = JsonNumber(r.plan_duration_s);
  j["schedule"] = r.schedule;
  j["timestep_s"] = JsonNumber(r.timestep_s);
  j["control_period_s"] = JsonNumber(r.control_period_s);
  j["realtime_factor"] = JsonNumber(r.realtime_factor);
  j["wall_time_s"] = JsonNumber(r.wall_time_s);
  j["model_build_s"] = JsonNumber(r.model_build_s);
  j["completed"] = r.completed;
  j["feasible"] = r.feasible;
  j["verdict"] = r.Verdict();
  j["tracking"] = TrackingJson(r.tracking);
  j["slip"] = SlipJson(r.slip);
  j["collisions"] = CollisionsJson(r.collisions);
  j["limits"] = LimitsJson(r.limits);
  j["clearance"] = ClearanceJson(r.clearance);
  j["checks"] = ChecksJson(r.checks);
  j["warnings"] = r.warnings;
  if (r.open_loop) j["open_loop"] = OpenLoopJson(*r.open_loop);
  return j.dump(2) + "\n";
}

void WriteReportJson(const ReplayReport& report, const std::string& plan_path,
                     const std::string& path, const std::string& scenario_file) {
  WriteFileAtomically(path, ReportToJson(report, plan_path, scenario_file));
}

}  // namespace pathwarp

#endif  // PATHWARP_HAVE_SIM
