#include "pathwarp/tools/plan_limits.h"

#include <cmath>
#include <sstream>
#include <string>

#include "pathwarp/planner/format_number.h"
#include "pathwarp/planner/input_limits.h"
#include "pathwarp/planner/vehicle_model.h"
#include "pathwarp/tools/input_error.h"

namespace pathwarp {
namespace {}  // namespace

void CheckPlanLimits(const Plan& plan, const std::string& path) {
  auto too_many = [&](const char* key, double value, double max) {
    throw InputError(path, key,
                     FormatNumber(value) + ", more than the maximum of " + FormatNumber(max));
  };
  if (plan.harmonics > kMaxHarmonics) too_many("basis.harmonics", plan.harmonics, kMaxHarmonics);
  if (plan.state_names.size() > static_cast<size_t>(kMaxStates)) {
    too_many("state_names", static_cast<double>(plan.state_names.size()), kMaxStates);
  }
  if (plan.t.size() > kMaxPathPoints) {
    too_many("t", static_cast<double>(plan.t.size()), kMaxPathPoints);
  }
  const Eigen::MatrixXd& c = plan.coefficients;
  for (Eigen::Index i = 0; i < c.rows(); ++i) {
    for (Eigen::Index k = 0; k < c.cols(); ++k) {
      const double v = c(i, k);
      if (std::isfinite(v) && std::abs(v) <= kMaxMagnitude) continue;
      const std::string key = "coefficients[" + std::to_string(i) + "][" + std::to_string(k) + "]";
      if (!std::isfinite(v))
        throw InputError(path, key, "expected a finite number, got " + FormatNumber(v));
      throw InputError(path, key,
                       FormatNumber(v) + " is larger in magnitude than the maximum of " +
                           FormatNumber(kMaxMagnitude));
    }
  }
}

}  // namespace pathwarp
