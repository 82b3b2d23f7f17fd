// plan.json and plan.csv (INTERFACES.md section 4).
#ifndef PATHWARP_TOOLS_PLAN_IO_H_
#define PATHWARP_TOOLS_PLAN_IO_H_

#include <string>

#include "pathwarp/planner/plan.h"

namespace pathwarp {

// The format tag written to and required in plan.json.
inline constexpr const char* kPlanFormat = "pathwarp-plan/1";

// plan.json text: format, scenario, units, status (SolverStatusName),
// message, iterations, solve_time_ms, end_point_error, max_violation,
// state_names, input_names, basis {type: "fourier", harmonics},
// coefficients (m rows of 2K+1), t (N), states (N rows of n), inputs (N rows
// of m), history [{iteration, end_point_error, max_violation, residual_norm,
// step, damped}]. Numbers are written with enough digits to read back
// exactly; non-finite numbers are written as null. Throws
// std::invalid_argument when the plan's shapes disagree with its names
// (e.g. states.cols() != state_names.size()).
std::string PlanToJson(const Plan& plan);

// plan.csv text: a header row "t,<state_names>,<input_names>", then one row
// per path point. Non-finite numbers are written as nan, inf, -inf. Throws
// std::invalid_argument on inconsistent shapes, as PlanToJson.
std::string PlanToCsv(const Plan& plan);

// Write the above to `path` atomically (see atomic_file.h); throw
// std::runtime_error naming the path when the file cannot be written.
void WritePlanJson(const Plan& plan, const std::string& path);
void WritePlanCsv(const Plan& plan, const std::string& path);

// Reads a plan.json written by WritePlanJson. null numbers read as NaN;
// unknown keys are ignored; "message", "residual_norm" and "damped" are
// optional. Throws InputError (input_error.h) naming `path` and the key for
// a missing or unreadable file, invalid JSON, a wrong format tag, missing
// keys, wrong types or shapes that disagree with the names and harmonics.
Plan ReadPlanJson(const std::string& path);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_PLAN_IO_H_
