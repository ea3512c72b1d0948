#include "sweep/resolver.hpp"

#include "engine/case/case.hpp"

namespace froth::sweep {

CaseResolver engine_resolver() {
  return {[](const Json& user_case) { return froth::resolve_case(user_case); },
          [](const Json& resolved) { return froth::case_id(resolved); }};
}

}  // namespace froth::sweep
