#pragma once
// How the sweep turns a user case into the engine's resolved case and case_id. Injected, so the
// campaign logic can be tested without the engine's presets; `engine_resolver()` is the real one.
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace froth::sweep {

using Json = nlohmann::json;

struct CaseResolver {
  std::function<Json(const Json&)> resolve;           // throws froth::CaseError naming a case path
  std::function<std::string(const Json&)> case_id;    // of a resolved case
};

// froth::resolve_case and froth::case_id (engine/case/case.hpp).
CaseResolver engine_resolver();

}  // namespace froth::sweep
