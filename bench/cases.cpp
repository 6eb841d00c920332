#include "cases.hpp"

#include <fmt/format.h>

#include "frictionlab/core/error.hpp"

namespace frictionlab::bench {

study::Case find_case(const std::string& study_name, const std::string& id) {
  const study::Study* s = study::find_study(study_name);
  if (!s) throw InvalidParameter(fmt::format("no study '{}'", study_name));
  for (const auto& c : s->cases(study::Options{}))
    if (c.id == id) return c;
  throw InvalidParameter(fmt::format("study '{}' has no case '{}'", study_name, id));
}

}  // namespace frictionlab::bench
