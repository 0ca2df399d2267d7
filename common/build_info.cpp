#include "common/build_info.h"

#include "git_version.h"  // generated into the build tree: L2D_GIT_COMMIT

namespace l2d {

const char* build_git_commit() { return L2D_GIT_COMMIT; }

}  // namespace l2d
