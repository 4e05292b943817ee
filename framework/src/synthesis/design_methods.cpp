// The registered design methods: one entry per method (synthesis/design.h).

#include "pdeode/synthesis/backstepping_method.h"
#include "pdeode/synthesis/design.h"
#include "pdeode/synthesis/sylvester_design.h"

namespace pdeode::synthesis {

const std::vector<DesignMethodEntry>& DesignMethods() {
  static const std::vector<DesignMethodEntry> methods{
      {"sylvester", "the Sylvester-equation designs of Natarajan's paper (Theorems 3.4, 3.7, 4.4)",
       PdeRequirements{true, true}, &DesignWithSylvester},
      {"backstepping", "the backstepping laws and observers of Krstic et al. (synthesis/backstepping.h)",
       PdeRequirements{false, false}, &DesignWithBackstepping},
  };
  return methods;
}

}  // namespace pdeode::synthesis
