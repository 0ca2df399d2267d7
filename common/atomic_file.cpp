#include "common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>

namespace l2d {
namespace {

std::string errno_text() { return std::strerror(errno); }

/// Creates a new temporary file beside `path` (O_EXCL: a name nobody else holds); returns its fd.
int create_unique(const std::string& path, std::string& tmp_path) {
    static std::atomic<unsigned long> counter{0};
    for (int attempt = 0; attempt < 100; ++attempt) {
        tmp_path = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
        const int fd = ::open(tmp_path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0) return fd;
        if (errno != EEXIST) throw OutputError(path + ": cannot open for writing: " + errno_text());
    }
    throw OutputError(path + ": cannot create a temporary file beside it");
}

}  // namespace

AtomicFile::AtomicFile(std::filesystem::path path, std::size_t buffer_bytes)
    : path_(path.string()), buffer_(buffer_bytes, '\0') {
    fd_ = create_unique(path_, tmp_path_);
    // A large stream buffer keeps per-row logging cheap; it must be set before open().
    out_.rdbuf()->pubsetbuf(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    out_.open(tmp_path_, std::ios::out | std::ios::trunc | std::ios::binary);
    if (!out_) {
        const std::string why = errno_text();
        ::close(fd_);
        std::remove(tmp_path_.c_str());
        throw OutputError(path_ + ": cannot open for writing: " + why);
    }
}

AtomicFile::~AtomicFile() {
    if (committed_) return;
    out_.close();
    if (fd_ >= 0) ::close(fd_);
    std::remove(tmp_path_.c_str());
}

void AtomicFile::commit() {
    out_.flush();
    if (!out_) throw OutputError(path_ + ": write failed: " + errno_text());
    out_.close();
    if (out_.fail()) throw OutputError(path_ + ": close failed: " + errno_text());
    if (::fsync(fd_) != 0) throw OutputError(path_ + ": fsync failed: " + errno_text());
    ::close(fd_);
    fd_ = -1;
    if (std::rename(tmp_path_.c_str(), path_.c_str()) != 0)
        throw OutputError(path_ + ": cannot rename from " + tmp_path_ + ": " + errno_text());
    committed_ = true;
}

void write_file_atomically(const std::filesystem::path& path, const std::string& content) {
    AtomicFile file(path, 4096);
    file.stream() << content;
    file.commit();
}

std::optional<std::string> try_read_whole_file(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string read_whole_file(const std::filesystem::path& path) {
    std::optional<std::string> text = try_read_whole_file(path);
    if (!text) throw InputError(path.string() + ": cannot read: " + errno_text());
    return std::move(*text);
}

}  // namespace l2d
