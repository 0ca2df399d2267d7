#include "common/build_info.h"

#include "common/version.h"  // generated into the build tree (common/version.h.in)
#include "git_version.h"  // generated into the build tree: L2D_GIT_COMMIT

namespace l2d {

const char* build_git_commit() { return L2D_GIT_COMMIT; }

const char* build_version() { return L2D_VERSION_STRING; }

}  // namespace l2d
