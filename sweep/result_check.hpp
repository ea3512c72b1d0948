#pragma once
// A result.json found in a case folder is checked before it is ingested: it may be half of someone's
// edit, a file copied from another case, or written by a different froth. What is checked: a JSON
// object whose `status` is a string, whose `case_id` and `case` (the resolved case), when present,
// are the ones the driver expects, and whose numeric fields are numbers or null.
#include <filesystem>
#include <string>

#include "engine/case/case.hpp"

namespace froth::sweep {

// Empty when `result` may be ingested as case `case_id`, else what is wrong with it.
std::string result_problem(const Json& result, const std::string& case_id, const Json& expected_case);

// Renames DIR/result.json to DIR/result.json.rejected-<unix time> and returns the new path, so the
// file is kept for inspection but never read as this case's result again.
std::filesystem::path quarantine_result(const std::filesystem::path& case_dir);

}  // namespace froth::sweep
