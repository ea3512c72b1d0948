#pragma once
// The files of one run in its output directory: trajectory (H5MD) and checkpoint. Resuming is decided
// here: a checkpoint of the same case_id is continued, one of another case is refused.
#include <optional>
#include <string>

#include "engine/case/case.hpp"
#include "engine/io/checkpoint.hpp"

namespace froth {

// DIR/trajectory.h5md, the trajectory a run writes.
std::string trajectory_path(const std::string& out_dir);
// The trajectory to read in DIR: DIR itself when it is a file, else DIR/trajectory.h5md, else the
// trajectory.h5 of runs made before the .h5md name (if present).
std::string existing_trajectory_path(const std::string& dir);
// A run resumed in a folder from before the .h5md name continues its trajectory.h5 under the new name.
void adopt_legacy_trajectory(const std::string& out_dir);
std::string checkpoint_path(const std::string& out_dir);
// Writes the trajectory's XDMF sidecar (engine/io/xdmf.hpp); a failure comes back as a warning text.
std::optional<std::string> write_sidecar_or_warning(const std::string& trajectory_path);

// The checkpoint to resume from, if DIR holds one of this case; throws CaseError (path "--out") if DIR
// holds a checkpoint or result of a different case.
std::optional<Checkpoint> checkpoint_to_resume(const std::string& out_dir, const std::string& case_id);

}  // namespace froth
