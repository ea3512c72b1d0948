#pragma once
// Small vocabulary for reading a user's case: typed reads that normalise the value (so 20 and 20.0
// resolve alike) and throw CaseError naming the JSON path, the accepted range and what was given.
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "engine/case/case.hpp"

namespace froth::schema {

[[noreturn]] void fail(const std::string& path, const std::string& message);
[[noreturn]] void fail(const std::string& path, const std::string& message, const Json& got);

// Shortest round-trip text of a number (std::to_chars); bounds in messages use `approximate`.
std::string format_number(double value);
std::string approximate(double value);  // 6 significant digits

// A finite number (integers included); -0 reads as 0.
double number(const Json& value, const std::string& path);
// An integral number in [min, max]; 1e3 reads as 1000.
std::int64_t integer(const Json& value, const std::string& path, std::int64_t min, std::int64_t max);
std::string choice(const Json& value, const std::string& path, std::initializer_list<std::string_view> choices);
std::string choice(const Json& value, const std::string& path, const std::vector<std::string_view>& choices);

double positive(const Json& value, const std::string& path);          // > 0
double non_negative(const Json& value, const std::string& path);      // >= 0
double open_interval(const Json& value, const std::string& path, double low, double high);
// Throws "<path>: must be < <bound> (<why>) (got ...)" unless value < bound.
void require_below(double value, double bound, const std::string& path, const std::string& why, const Json& got);

// One JSON object of the case (e.g. `model`) being read: rejects keys outside `accepted` up front,
// and gives each key's user value or the default.
class Section {
 public:
  // `user` null or absent: nothing set. Throws unless it is an object with accepted keys only
  // (an empty `accepted` checks the type alone, for a caller with its own message).
  Section(const Json* user, std::string path, std::vector<std::string> accepted);

  bool has(const std::string& key) const;
  const Json& user(const std::string& key) const;
  // The user's value if set, else `fallback`.
  const Json& value_or(const std::string& key, const Json& fallback) const;
  std::string path(const std::string& key) const;
  // Throws "<path>: <why> (got ...)" if the key is set.
  void forbid(const std::string& key, const std::string& why) const;

 private:
  const Json* user_;
  std::string path_;
};

}  // namespace froth::schema
