#include "engine/case/json_file.hpp"

#include <fstream>
#include <sstream>
#include <vector>

namespace froth {

namespace {

// Tracks the JSON path of the value being parsed and the nesting depth, building the document with
// nlohmann's own DOM builder; a lexer or parser error is reported at the path reached.
class CheckedBuilder {
 public:
  explicit CheckedBuilder(Json& result) : dom_(result, false) {}

  bool null() { return value() && dom_.null(); }
  bool boolean(bool v) { return value() && dom_.boolean(v); }
  bool number_integer(Json::number_integer_t v) { return value() && dom_.number_integer(v); }
  bool number_unsigned(Json::number_unsigned_t v) { return value() && dom_.number_unsigned(v); }
  bool number_float(Json::number_float_t v, const Json::string_t& s) { return value() && dom_.number_float(v, s); }
  bool string(Json::string_t& v) { return value() && dom_.string(v); }
  bool binary(Json::binary_t& v) { return value() && dom_.binary(v); }
  bool start_object(std::size_t n) { return open(false) && dom_.start_object(n); }
  bool key(Json::string_t& k) {
    frames_.back().key = k;
    return dom_.key(k);
  }
  bool end_object() { return close() && dom_.end_object(); }
  bool start_array(std::size_t n) { return open(true) && dom_.start_array(n); }
  bool end_array() { return close() && dom_.end_array(); }
  bool parse_error(std::size_t position, const std::string& token, const nlohmann::detail::exception& error) {
    std::string message = error.what();
    // "[json.exception.out_of_range.406] number overflow parsing '1e999'" -> the text after the tag.
    if (const std::size_t tag = message.find("] "); tag != std::string::npos) message = message.substr(tag + 2);
    if (error.id == 406) message += " (numbers must be finite doubles, |x| < 1.8e308)";
    throw CaseError(path_here(), "not valid JSON at byte " + std::to_string(position) + " (near '" + token +
                                     "'): " + message);
  }

 private:
  struct Frame {
    bool array = false;
    std::size_t index = 0;
    std::string key;
  };

  std::string path_here() const {
    std::string path;
    std::size_t shown = 0;
    for (const Frame& frame : frames_) {
      if (++shown > 8) {  // a path 64 levels deep is noise past its start
        path += "... (" + std::to_string(frames_.size()) + " levels)";
        break;
      }
      if (frame.array)
        path += "[" + std::to_string(frame.index) + "]";
      else if (!frame.key.empty())
        path += (path.empty() ? "" : ".") + frame.key;
    }
    return path.empty() ? "(document)" : path;
  }
  // Counts a finished element of an array (so the path names the element being read).
  bool value() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
    return true;
  }
  bool open(bool array) {
    if (static_cast<int>(frames_.size()) >= max_json_depth)
      throw CaseError(path_here(), "nested deeper than " + std::to_string(max_json_depth) + " levels");
    frames_.push_back({array, 0, ""});
    return true;
  }
  bool close() {
    frames_.pop_back();
    return value();
  }

  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::vector<Frame> frames_;
};

}  // namespace

Json parse_json_text(std::istream& in, const std::string& source) {
  Json result;
  CheckedBuilder builder(result);
  try {
    Json::sax_parse(in, &builder);
  } catch (const CaseError&) {
    throw;
  } catch (const std::exception& error) {
    throw CaseError(source, std::string("cannot be read as JSON: ") + error.what());
  }
  if (result.is_discarded()) throw CaseError(source, "not valid JSON");
  return result;
}

Json read_json_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CaseError(file, "cannot open the file");
  return parse_json_text(in, file);
}

}  // namespace froth
