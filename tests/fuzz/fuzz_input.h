// Helpers of the libFuzzer targets (tests/fuzz/README.md): readers that take a path get the
// fuzzer's input through one file per process, rewritten for every input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace l2d::fuzz {

/// Writes the input to this process's scratch file ($TMPDIR or /tmp, removed at exit) and
/// returns its path.
std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& suffix);

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
    return {reinterpret_cast<const char*>(data), size};
}

}  // namespace l2d::fuzz
