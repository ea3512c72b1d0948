#pragma once
// Reading a user's JSON file (a case, a campaign, a result) without trusting it: every failure is a
// CaseError naming the JSON path where the text went wrong, never an uncaught library exception or a
// stack overflow. A number too large for a double (1e999) and nesting deeper than max_json_depth are
// refused like a syntax error.
#include <iosfwd>
#include <string>

#include "engine/case/case.hpp"

namespace froth {

// Deep enough for every froth document (positions nest 3 deep); shallow enough that no recursive
// walk of the value can exhaust the stack.
inline constexpr int max_json_depth = 64;

// Throws CaseError(path, message): path is the JSON path of the offending value ("run.strain",
// "sweeps[0]"), or `source` when the document itself cannot be read.
Json parse_json_text(std::istream& in, const std::string& source);
Json read_json_file(const std::string& file);

}  // namespace froth
