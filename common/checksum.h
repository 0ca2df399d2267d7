// The one checksum of the project: FNV-1a 64 over bytes. It guards LSTM model files (the
// `checksum fnv1a64` line, controller/lstm_model.h) and names sweep points (tools/sweep/point_id.h).
// Not cryptographic: it catches truncation, corruption and edits, not tampering. (The shipped
// data's published SHA-256 sums are checked with coreutils' sha256sum.)
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace l2d {

std::uint64_t fnv1a64(std::string_view bytes);
/// fnv1a64 as 16 lowercase hex digits.
std::string fnv1a64_hex(std::string_view bytes);

}  // namespace l2d
