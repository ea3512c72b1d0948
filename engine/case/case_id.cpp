// canonical_json and case_id (physics.md 13; the exact byte format is in docs/case-reference.md).
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "engine/case/case.hpp"
#include "engine/case/configuration_file.hpp"
#include "engine/version.hpp"

namespace froth {
namespace {

// Shortest text that reads back as the same double; always marked as a real number (".0" added to
// integral values), so a real and an integer never print alike.
void write_real(double x, std::string& out) {
  if (!std::isfinite(x)) throw std::invalid_argument("canonical_json: non-finite number");
  if (x == 0) x = 0;  // -0 prints as 0.0
  char text[64];
  const auto end = std::to_chars(text, text + sizeof text, x).ptr;
  const std::string_view s(text, static_cast<std::size_t>(end - text));
  out += s;
  if (s.find_first_of(".e") == std::string_view::npos) out += ".0";
}

void write(const Json& value, std::string& out) {
  switch (value.type()) {
    case Json::value_t::object: {
      // nlohmann's object is a std::map: keys already in byte order.
      out += '{';
      bool first = true;
      for (const auto& [key, item] : value.items()) {
        if (!first) out += ',';
        first = false;
        out += Json(key).dump();
        out += ':';
        write(item, out);
      }
      out += '}';
      return;
    }
    case Json::value_t::array: {
      out += '[';
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (i > 0) out += ',';
        write(value[i], out);
      }
      out += ']';
      return;
    }
    case Json::value_t::number_float:
      write_real(value.get<double>(), out);
      return;
    default:  // null, boolean, string (escaped as JSON), integers
      out += value.dump();
  }
}

}  // namespace

std::string canonical_json(const Json& value) {
  std::string out;
  write(value, out);
  return out;
}

std::string case_id(const Json& resolved_case) {
  // The configuration file enters by its content hash only: moving the file keeps the id.
  Json identity = resolved_case;
  if (identity.contains("particles") && identity["particles"].is_object()) identity["particles"].erase("from");
  const Json hashed = {{"case", identity}, {"model_version", model_version}};
  return case_file::hex16(case_file::fnv1a64(canonical_json(hashed)));
}

}  // namespace froth
