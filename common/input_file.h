// Bounded reading of user input files. Every reader of a file the user names (lead profiles, IDM
// parameter files, trajectory files, model files, grid files) goes through one of these, so that
// a FIFO, a device (/dev/zero), a directory or an oversized file is refused at once with one
// InputError that names the file, instead of blocking forever or growing without bound.
//   - The file is opened O_NONBLOCK (opening a FIFO without a writer never blocks), fstat'ed and
//     must be a regular file (S_ISREG) of at most `max_bytes`; then it is read, and a file that
//     grew beyond `max_bytes` while being read is refused too.
//   - `what` names the input in messages, e.g. "lead profile":
//       "<path>: is a FIFO, not a regular file (lead profile)"
//       "<path>: lead profile is 8589934592 bytes, above the limit of 67108864 bytes"
//       "<path>: cannot open lead profile: No such file or directory"
#pragma once

#include <cstdint>
#include <string>

namespace l2d {

/// Size caps [bytes] of the project's inputs (generous: the largest shipped file of each kind is
/// far below them, see data/).
inline constexpr std::uint64_t kMaxSmallCsvBytes = 64ull << 20;       ///< lead profiles, parameter files, summaries
inline constexpr std::uint64_t kMaxTrajectoryFileBytes = 1ull << 30;  ///< OpenACC / ARED / CIRCLES files (shipped: < 1 MB each)
inline constexpr std::uint64_t kMaxModelFileBytes = 16ull << 20;      ///< .l2dm models (shipped: ~0.3 MB)
inline constexpr std::uint64_t kMaxGridFileBytes = 16ull << 20;       ///< sweep grid files

/// Throws the InputError above unless `path` is a regular file of at most max_bytes. Returns its size.
std::uint64_t check_regular_file(const std::string& path, std::uint64_t max_bytes, const std::string& what);

/// The whole content of `path`, with the checks above, without a leading UTF-8 byte order mark
/// (every input is text); throws InputError, also for UTF-16 text (a UTF-16 byte order mark).
std::string read_regular_file(const std::string& path, std::uint64_t max_bytes, const std::string& what);

/// read_regular_file's bytes as they are on disk, a byte order mark included: for a reader that
/// must see the file's first bytes (bridge/sumo_file.h: gzip's magic bytes) before it drops one.
std::string read_regular_file_bytes(const std::string& path, std::uint64_t max_bytes, const std::string& what);

/// `text` without a leading UTF-8 byte order mark (spreadsheet exports write one).
std::string without_utf8_bom(std::string text);

}  // namespace l2d
