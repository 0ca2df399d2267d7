#include "common/file_lock.h"

#include "common/error.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

namespace l2d {
namespace {

/// How often try_take opens the file anew when the one it locked was removed meanwhile (each time
/// by a holder that then finished: a busy lock returns at once).
constexpr int kMaxReopens = 100;

bool same_file(int fd, const std::string& path) {
    struct stat held {}, named {};
    return ::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
           held.st_dev == named.st_dev;
}

}  // namespace

std::optional<FileLock> FileLock::try_take(std::string path, const std::string& error_prefix) {
    const std::string prefix = error_prefix.empty() ? "cannot lock " + path + ": " : error_prefix;
    for (int attempt = 0; attempt <= kMaxReopens; ++attempt) {
        const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) throw OutputError(prefix + std::strerror(errno));
        if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
            const int err = errno;
            ::close(fd);
            if (err == EWOULDBLOCK) return std::nullopt;
            throw OutputError(prefix + std::strerror(err));
        }
        if (same_file(fd, path)) return FileLock(std::move(path), fd);
        ::close(fd);  // removed by its holder after this opened it: not the lock any more
    }
    return std::nullopt;  // taken and released over and over: busy
}

FileLock::FileLock(FileLock&& other) noexcept : path_(std::move(other.path_)), fd_(std::exchange(other.fd_, -1)) {}

FileLock& FileLock::operator=(FileLock&& other) noexcept {
    if (this != &other) {
        release();
        path_ = std::move(other.path_);
        fd_ = std::exchange(other.fd_, -1);
    }
    return *this;
}

FileLock::~FileLock() { release(); }

void FileLock::release() noexcept {
    if (fd_ < 0) return;
    ::unlink(path_.c_str());  // while still holding the lock (see the header)
    ::close(fd_);
    fd_ = -1;
}

}  // namespace l2d
