#include "pathwarp/planner/scenario.h"

namespace pathwarp {

double MetersPerUnit(LengthUnit unit) { return unit == LengthUnit::kInch ? 0.0254 : 1.0; }

const char* LengthUnitName(LengthUnit unit) { return unit == LengthUnit::kInch ? "inch" : "m"; }

const char* ControllerName(Controller controller) {
  return controller == Controller::kTracking ? "tracking" : "open-loop";
}

bool ParseController(const std::string& name, Controller* controller) {
  for (const Controller c : {Controller::kTracking, Controller::kOpenLoop}) {
    if (name == ControllerName(c)) {
      *controller = c;
      return true;
    }
  }
  return false;
}

int VehicleGeometry::num_steerable() const {
  int n = 0;
  for (const TrailerGeometry& t : trailers) n += t.steerable ? 1 : 0;
  return n;
}

}  // namespace pathwarp
