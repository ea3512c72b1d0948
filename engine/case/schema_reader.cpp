#include "engine/case/schema_reader.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace froth::schema {

void fail(const std::string& path, const std::string& message) { throw CaseError(path, message); }

void fail(const std::string& path, const std::string& message, const Json& got) {
  throw CaseError(path, message + " (got " + got.dump() + ")");
}

std::string format_number(double value) {
  char text[64];
  const auto result = std::to_chars(text, text + sizeof text, value);
  return std::string(text, result.ptr);
}

std::string approximate(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

double number(const Json& value, const std::string& path) {
  if (!value.is_number()) fail(path, "must be a number", value);
  const double x = value.get<double>();
  if (!std::isfinite(x)) fail(path, "must be a finite number");
  return x == 0 ? 0.0 : x;  // -0 and 0 are one case
}

std::int64_t integer(const Json& value, const std::string& path, std::int64_t min, std::int64_t max) {
  const std::string range = "must be an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (value.is_number_unsigned()) {
    const auto u = value.get<std::uint64_t>();
    // JSON reads 0 and every other non-negative integer as unsigned: min applies here too.
    if (u > static_cast<std::uint64_t>(max) || static_cast<std::int64_t>(u) < min) fail(path, range, value);
    return static_cast<std::int64_t>(u);
  }
  if (value.is_number_integer()) {
    const auto i = value.get<std::int64_t>();
    if (i < min || i > max) fail(path, range, value);
    return i;
  }
  if (!value.is_number()) fail(path, "must be an integer", value);
  const double x = value.get<double>();
  if (!std::isfinite(x) || x != std::floor(x)) fail(path, "must be an integer", value);
  if (x < static_cast<double>(min) || x > static_cast<double>(max)) fail(path, range, value);
  return static_cast<std::int64_t>(x);
}

std::string choice(const Json& value, const std::string& path, std::initializer_list<std::string_view> choices) {
  return choice(value, path, std::vector<std::string_view>(choices));
}

std::string choice(const Json& value, const std::string& path, const std::vector<std::string_view>& choices) {
  std::string accepted;
  for (const auto c : choices) accepted += (accepted.empty() ? "" : ", ") + std::string(c);
  if (value.is_string()) {
    const auto& s = value.get_ref<const std::string&>();
    for (const auto c : choices)
      if (s == c) return s;
  }
  fail(path, "must be one of " + accepted, value);
}

double positive(const Json& value, const std::string& path) {
  const double x = number(value, path);
  if (!(x > 0)) fail(path, "must be > 0", value);
  return x;
}

double non_negative(const Json& value, const std::string& path) {
  const double x = number(value, path);
  if (!(x >= 0)) fail(path, "must be >= 0", value);
  return x;
}

double open_interval(const Json& value, const std::string& path, double low, double high) {
  const double x = number(value, path);
  if (!(x > low && x < high))
    fail(path, "must be in (" + format_number(low) + ", " + format_number(high) + ")", value);
  return x;
}

void require_below(double value, double bound, const std::string& path, const std::string& why, const Json& got) {
  if (!(value < bound)) fail(path, "must be < " + approximate(bound) + " (" + why + ")", got);
}

Section::Section(const Json* user, std::string path, std::vector<std::string> accepted)
    : user_(user != nullptr && !user->is_null() ? user : nullptr), path_(std::move(path)) {
  if (user_ == nullptr) return;
  if (!user_->is_object()) fail(path_, "must be an object", *user_);
  if (accepted.empty()) return;  // the caller says what it takes instead
  for (const auto& [key, value] : user_->items()) {
    bool known = false;
    for (const auto& a : accepted) known = known || a == key;
    if (known) continue;
    std::string list;
    for (const auto& a : accepted) list += (list.empty() ? "" : ", ") + a;
    fail(this->path(key), "unknown key (accepted: " + list + ")");
  }
}

bool Section::has(const std::string& key) const { return user_ != nullptr && user_->contains(key); }

const Json& Section::user(const std::string& key) const { return user_->at(key); }

const Json& Section::value_or(const std::string& key, const Json& fallback) const {
  return has(key) ? user(key) : fallback;
}

std::string Section::path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void Section::forbid(const std::string& key, const std::string& why) const {
  if (has(key)) fail(path(key), why, user(key));
}

}  // namespace froth::schema
