// Output files that appear complete or not at all: everything is written to "<path>.tmp" and
// renamed onto <path> by commit(). A file that is never committed is removed on destruction, so
// an error or a crash-free early exit never leaves a half-written result behind.
#pragma once

#include <fstream>
#include "bridge/errors.h"

#include <string>

namespace l2d {

class AtomicFile {
public:
    /// Opens "<path>.tmp" for writing; throws OutputError naming the path if it cannot.
    explicit AtomicFile(std::string path, std::size_t buffer_bytes = 1 << 16);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    std::ofstream& stream() { return out_; }
    /// Flushes, closes and renames onto the final path; throws OutputError on any write failure.
    void commit();
    const std::string& path() const { return path_; }

private:
    std::string path_;
    std::string tmp_path_;
    std::string buffer_;
    std::ofstream out_;
    bool committed_ = false;
};

/// Writes a whole small file atomically.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace l2d
