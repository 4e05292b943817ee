#include "pdeode/pde/operator.h"

namespace pdeode {

const char* ToString(Role role) {
  switch (role) {
    case Role::kActuator: return "actuator";
    case Role::kSensor: return "sensor";
  }
  return "?";
}

const char* ToString(StiffnessClass stiffness) {
  switch (stiffness) {
    case StiffnessClass::kParabolic: return "parabolic";
    case StiffnessClass::kHyperbolic: return "hyperbolic";
  }
  return "?";
}

}  // namespace pdeode
