#pragma once
// The files of one run in its output directory: trajectory (H5MD) and checkpoint. Resuming is decided
// here: a checkpoint of the same case_id is continued, one of another case is refused.
#include <optional>
#include <string>

#include "engine/case/case.hpp"
#include "engine/io/checkpoint.hpp"

namespace froth {

std::string trajectory_path(const std::string& out_dir);
std::string checkpoint_path(const std::string& out_dir);

// The checkpoint to resume from, if DIR holds one of this case; throws CaseError (path "--out") if DIR
// holds a checkpoint or result of a different case.
std::optional<Checkpoint> checkpoint_to_resume(const std::string& out_dir, const std::string& case_id);

}  // namespace froth
