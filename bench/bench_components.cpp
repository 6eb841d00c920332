// Per-period cost of the controllers, compensators and estimators a servo loop calls, each with
// the parameters of the study that uses it. Registered from main as the components land.
#include "harness.hpp"

namespace frictionlab::bench {

void register_components() {}

}  // namespace frictionlab::bench
