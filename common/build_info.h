// What the build records of itself.
#pragma once

namespace l2d {

/// The git commit the build was made from: 40 hex digits, with "-dirty" when the tree had
/// uncommitted changes to tracked files, or "unknown" outside a git checkout (refreshed at every
/// build by tools/cmake/git_version.cmake). Every run's manifest records it (bridge/run.h), and
/// `learn2drive --version` prints it.
const char* build_git_commit();

/// The project version the library was built as ("0.1.0"): L2D_VERSION_STRING of common/version.h
/// at its build, which a program compiled against other headers may compare with its own.
const char* build_version();

}  // namespace l2d
