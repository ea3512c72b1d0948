#include "engine/scenes/run_files.hpp"

#include <filesystem>
#include <fstream>

#include "engine/io/h5md.hpp"
#include "engine/io/xdmf.hpp"

namespace froth {

std::string trajectory_path(const std::string& out_dir) {
  return (std::filesystem::path(out_dir) / trajectory_file_name).string();
}

std::string existing_trajectory_path(const std::string& dir) {
  if (std::filesystem::is_regular_file(dir)) return dir;
  const std::filesystem::path legacy = std::filesystem::path(dir) / legacy_trajectory_file_name;
  const std::string current = trajectory_path(dir);
  return !std::filesystem::exists(current) && std::filesystem::exists(legacy) ? legacy.string() : current;
}

void adopt_legacy_trajectory(const std::string& out_dir) {
  const std::filesystem::path legacy = std::filesystem::path(out_dir) / legacy_trajectory_file_name;
  const std::string current = trajectory_path(out_dir);
  if (std::filesystem::exists(legacy) && !std::filesystem::exists(current)) std::filesystem::rename(legacy, current);
}

std::optional<std::string> write_sidecar_or_warning(const std::string& trajectory_path) {
  try {
    write_xdmf_sidecar(trajectory_path);
    return std::nullopt;
  } catch (const std::exception& e) {
    return "the XDMF sidecar of " + trajectory_path + " was not written: " + e.what();
  }
}

std::string checkpoint_path(const std::string& out_dir) {
  return (std::filesystem::path(out_dir) / "checkpoint.h5").string();
}

namespace {

std::optional<std::string> result_case_id(const std::string& out_dir) {
  std::ifstream in(std::filesystem::path(out_dir) / "result.json");
  if (!in) return std::nullopt;
  try {
    const Json result = Json::parse(in);
    if (result.contains("case_id") && result["case_id"].is_string()) return result["case_id"].get<std::string>();
  } catch (const Json::exception&) {
  }
  return std::nullopt;
}

void refuse_other_case(const std::string& out_dir, const std::string& found, const std::string& case_id,
                       const char* what) {
  throw CaseError("--out", "directory " + out_dir + " holds the " + what + " of another case (" + found +
                               ", this case is " + case_id + "); choose another --out or remove it");
}

}  // namespace

std::optional<Checkpoint> checkpoint_to_resume(const std::string& out_dir, const std::string& case_id) {
  if (const auto other = result_case_id(out_dir); other && *other != case_id)
    refuse_other_case(out_dir, *other, case_id, "result");
  const std::string path = checkpoint_path(out_dir);
  if (!std::filesystem::exists(path)) return std::nullopt;
  const auto found = checkpoint_case_id(path);
  if (!found) throw CaseError("--out", "checkpoint " + path + " cannot be read; remove it to start afresh");
  if (*found != case_id) refuse_other_case(out_dir, *found, case_id, "checkpoint");
  return read_checkpoint(path);
}

}  // namespace froth
