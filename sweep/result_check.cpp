#include "sweep/result_check.hpp"

#include <ctime>
#include <string>
#include <vector>

#include "engine/interactions/direct_force.hpp"
#include "sweep/campaign.hpp"

namespace froth::sweep {

namespace {

// The fields the database stores as numbers (db/store.cpp): a string there would be stored as NULL.
// Every direct force law has its eta_r part (the registry's order).
std::vector<std::string> numeric_fields() {
  std::vector<std::string> fields = {"eta_r", "eta_r_stderr", "eta_r_parts.solvent", "eta_r_parts.stresslet",
                                     "eta_r_parts.lubrication"};
  for (const DirectLawSchema& law : direct_law_schemas()) fields.push_back("eta_r_parts." + law.name);
  for (const char* field : {"blocks", "steps", "strain", "min_gap", "solver.iterations_mean", "solver.iterations_max",
                            "solver.final_residual", "wall_seconds", "setup_seconds", "cpu_seconds", "q6_mean",
                            "crystalline_fraction", "g_eta_mean"})
    fields.emplace_back(field);
  return fields;
}

std::string series_problem(const Json& series) {
  if (!series.is_array()) return "series is not an array";
  for (std::size_t i = 0; i < series.size(); ++i) {
    const Json& point = series[i];
    if (!point.is_array() || point.size() < 2) return "series[" + std::to_string(i) + "] is not a [strain, eta_r] pair";
    for (const Json& value : point)
      if (!value.is_number() && !value.is_null())
        return "series[" + std::to_string(i) + "] holds " + value.dump() + ", not a number";
  }
  return "";
}

}  // namespace

std::string result_problem(const Json& result, const std::string& case_id, const Json& expected_case) {
  if (!result.is_object()) return "it is not a JSON object";
  if (!result.contains("status") || !result["status"].is_string()) return "status is missing or not a string";
  if (result.contains("case_id") && result["case_id"] != case_id)
    return "case_id is " + result["case_id"].dump() + ", not \"" + case_id + "\"";
  if (result.contains("case") && result["case"] != expected_case)
    return "its resolved case differs from the case " + case_id + " (the file belongs to another case)";
  for (const std::string& field : numeric_fields())
    if (const Json* value = find_at_path(result, field); value && !value->is_number() && !value->is_null())
      return field + " is " + value->dump() + ", not a number";
  if (const Json* value = find_at_path(result, "engine_version"); value && !value->is_string())
    return "engine_version is not a string";
  if (result.contains("series")) return series_problem(result["series"]);
  return "";
}

std::filesystem::path quarantine_result(const std::filesystem::path& case_dir) {
  const std::filesystem::path from = case_dir / "result.json";
  const std::filesystem::path to = case_dir / ("result.json.rejected-" + std::to_string(std::time(nullptr)));
  std::filesystem::rename(from, to);
  return to;
}

}  // namespace froth::sweep
