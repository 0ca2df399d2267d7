// The one checksum of the project: FNV-1a 64 over bytes. It guards LSTM model files (the
// `checksum fnv1a64` line, controller/lstm_model.h), names sweep points (tools/sweep/point_id.h)
// and guards their files (the commit record, tools/sweep/point_store.h).
// Not cryptographic: it catches truncation, corruption and edits, not tampering. (The shipped
// data's published SHA-256 sums are checked with coreutils' sha256sum.)
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace l2d {

inline constexpr std::uint64_t kFnv1a64Offset = 0xcbf29ce484222325ULL;

/// FNV-1a 64 of `bytes`, continuing from `state` (the hash of the bytes before them), so a file
/// can be hashed in pieces: fnv1a64(b, fnv1a64(a)) == fnv1a64(a + b).
std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t state = kFnv1a64Offset);
/// fnv1a64 of a file's bytes, read in pieces, and its size [bytes]; false when it cannot be read.
bool fnv1a64_file(const std::string& path, std::uint64_t& hash, std::uint64_t& size);
/// fnv1a64 as 16 lowercase hex digits.
std::string fnv1a64_hex(std::string_view bytes);
/// A 64-bit hash as 16 lowercase hex digits.
std::string hex16(std::uint64_t value);

/// One line of a checksum list (a sweep point's commit record, a run's inputs.sum):
/// "fnv1a64 <16 hex digits> <size in bytes> <name>", the name being the rest of the line.
struct ChecksumLine {
    std::string hex;
    std::uint64_t size = 0;
    std::string name;
};
/// The first line of a run's inputs.sum (bridge/run.h; read by the sweep, tools/sweep/point_store.h).
inline constexpr const char* kRunInputsMagic = "l2d-run-inputs 1";
/// The line for the file at `path`, named `name`; false when the file cannot be read.
bool checksum_line_of(const std::string& path, const std::string& name, std::string& line);
/// Parses such a line (without its newline); false when it is not one.
bool parse_checksum_line(const std::string& line, ChecksumLine& out);

}  // namespace l2d
