// Size limits on a plan read from plan.json (docs/interfaces.md): the plan's
// numbers must be finite and of a size the model can integrate.
#ifndef PATHWARP_TOOLS_PLAN_LIMITS_H_
#define PATHWARP_TOOLS_PLAN_LIMITS_H_

#include <string>

#include "pathwarp/planner/plan.h"

namespace pathwarp {

// Throws InputError naming `path`, the key and the maximum when `plan`
// exceeds a limit of pathwarp/planner/input_limits.h: more harmonics, path
// points or states than allowed, or a non-finite coefficient or one larger
// in magnitude than kMaxMagnitude.
void CheckPlanLimits(const Plan& plan, const std::string& path);

}  // namespace pathwarp

#endif  // PATHWARP_TOOLS_PLAN_LIMITS_H_
