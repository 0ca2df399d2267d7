// Output files that appear complete or not at all. Everything is written to a temporary file with
// a unique name in the target's directory ("<path>.tmp.<pid>.<n>", created exclusively, so
// concurrent writers such as job-array tasks never share one), flushed to disk (fsync) and renamed
// onto the target (atomic within a filesystem). A file that is never committed is removed, so an
// error never leaves a half-written result behind. Errors are OutputError with the path and errno text.
#pragma once

#include "error.h"

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

namespace l2d {

class AtomicFile {
public:
    /// Creates the temporary file beside `path`; throws OutputError if it cannot.
    explicit AtomicFile(std::filesystem::path path, std::size_t buffer_bytes = 1 << 16);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ofstream& stream() { return out_; }
    /// Flushes, fsyncs, closes and renames onto the final path; throws OutputError on any failure.
    void commit();
    const std::string& path() const { return path_; }

private:
    std::string path_;
    std::string tmp_path_;
    std::string buffer_;
    std::ofstream out_;
    int fd_ = -1;  ///< the temporary file, kept open for fsync
    bool committed_ = false;
};

/// Replaces `path` by `content` atomically; throws OutputError.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

/// The whole content of `path`; throws InputError("<path>: cannot read: <reason>").
std::string read_whole_file(const std::filesystem::path& path);
/// The whole content of `path`, or nullopt when it cannot be read (for files that may be missing).
std::optional<std::string> try_read_whole_file(const std::filesystem::path& path);

}  // namespace l2d
