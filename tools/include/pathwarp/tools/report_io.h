// report.json (INTERFACES.md section 5): the replay's figures and checks.
// Available when built with the sim library (PATHWARP_HAVE_SIM).
#ifndef PATHWARP_TOOLS_REPORT_IO_H_
#define PATHWARP_TOOLS_REPORT_IO_H_

#ifdef PATHWARP_HAVE_SIM

#include <string>

#include "pathwarp/sim/replay.h"

namespace pathwarp {

// The format tag written to report.json.
inline constexpr const char* kReportFormat = "pathwarp-replay/1";

// report.json text, SI units and degrees: format, plan (`plan_path` as
// given), scenario_file, controller, duration_s, plan_duration_s, schedule
// ("constant" or "time-optimal"), timestep_s,
// control_period_s, realtime_factor, wall_time_s, model_build_s, completed,
// feasible, verdict, tracking {max_position_error_m, rms_position_error_m,
// max_heading_error_deg, max_hitch_error_deg, max_trailer_heading_error_deg,
// final_position_error_m, final_heading_error_deg, max_axle_position_error_m
// [], final_axle_position_error_m [], final_body_heading_error_deg [],
// goal_position_error_m, goal_heading_error_deg}, slip {max_lateral_mps,
// max_longitudinal_mps, worst_wheel, max_cross_check_difference_mps, wheels
// [{name, max_slip_mps, off_ground_s}]}, collisions {count, first_time_s,
// max_penetration_m, steps_in_contact, pairs [{vehicle_geom, obstacle_geom,
// first_time_s, max_penetration_m}], ground_contact_steps,
// ground_contact_geoms []}, limits {max_steering_deg, max_jackknife_deg,
// max_wheel_steer_deg, max_commanded_wheel_steer_deg, steer_range_deg,
// hitch_range_deg, steer_limit_active_s, hitch_limit_active_s}, clearance
// {min_m, body, obstacle, time_s} (all null without obstacles), checks
// [{name, passed, value, threshold, message}], warnings, and open_loop
// {feasible, max_position_error_m, rms_position_error_m,
// final_position_error_m, final_heading_error_deg, max_heading_error_deg,
// max_slip_mps} when the report has open-loop figures. Non-finite numbers
// and unset optionals are written as null.
std::string ReportToJson(const ReplayReport& report, const std::string& plan_path,
                         const std::string& scenario_file = "");

// Writes the above to `path` atomically (atomic_file.h); throws
// std::runtime_error naming the path when it cannot be written.
void WriteReportJson(const ReplayReport& report, const std::string& plan_path,
                     const std::string& path, const std::string& scenario_file = "");

}  // namespace pathwarp

#endif  // PATHWARP_HAVE_SIM

#endif  // PATHWARP_TOOLS_REPORT_IO_H_
