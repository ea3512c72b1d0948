#include "engine/version.hpp"

#include "froth_build_info.hpp"

namespace froth {

std::string engine_version() { return std::string(FROTH_VERSION) + " (" + FROTH_GIT_REVISION + ")"; }
std::string git_revision() { return FROTH_GIT_REVISION; }

}  // namespace froth
