// Whole-file writes that readers (and a killed writer) never see half done: write a temporary
// file beside the target, then rename it over the target (rename is atomic within a filesystem).
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace l2d::sweep {

/// A file or directory of the sweep could not be written (message names the path).
struct SweepIoError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Replaces `path` by `content` atomically; throws SweepIoError.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// The whole content of `path`; throws SweepIoError when it cannot be read.
std::string read_whole_file(const std::filesystem::path& path);

}  // namespace l2d::sweep
