#include "bridge/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace l2d {

AtomicFile::AtomicFile(std::string path, std::size_t buffer_bytes)
    : path_(std::move(path)), tmp_path_(path_ + ".tmp"), buffer_(buffer_bytes, '\0') {
    // A large stream buffer keeps per-row logging cheap; it must be set before open().
    out_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    out_.open(tmp_path_, std::ios::out | std::ios::trunc | std::ios::binary);
    if (!out_) throw OutputError(tmp_path_ + ": cannot open for writing: " + std::strerror(errno));
}

AtomicFile::~AtomicFile() {
    if (!committed_) {
        out_.close();
        std::remove(tmp_path_.c_str());
    }
}

void AtomicFile::commit() {
    out_.flush();
    if (!out_) throw OutputError(tmp_path_ + ": write failed");
    out_.close();
    if (out_.fail()) throw OutputError(tmp_path_ + ": close failed");
    if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0)
        throw OutputError(path_ + ": cannot rename from " + tmp_path_ + ": " + std::strerror(errno));
    committed_ = true;
}

void write_file_atomically(const std::string& path, const std::string& content) {
    AtomicFile file(path, 4096);
    file.stream() << content;
    file.commit();
}

}  // namespace l2d
