#include "common/input_file.h"

#include "common/error.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace l2d {
namespace {

const char* file_kind(mode_t mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a plain file";
}

/// Opens `path` without blocking and checks it; returns the fd (caller closes) and its size.
int open_checked(const std::string& path, std::uint64_t max_bytes, const std::string& what, std::uint64_t& size) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) throw InputError(path + ": cannot open " + what + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const std::string why = std::strerror(errno);
        ::close(fd);
        throw InputError(path + ": cannot read " + what + ": " + why);
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd);
        throw InputError(path + ": is " + file_kind(st.st_mode) + ", not a regular file (" + what + ")");
    }
    size = static_cast<std::uint64_t>(st.st_size);
    if (size > max_bytes) {
        ::close(fd);
        throw InputError(path + ": " + what + " is " + std::to_string(size) + " bytes, above the limit of " +
                         std::to_string(max_bytes) + " bytes");
    }
    return fd;
}

}  // namespace

std::uint64_t check_regular_file(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
    std::uint64_t size = 0;
    ::close(open_checked(path, max_bytes, what, size));
    return size;
}

std::string without_utf8_bom(std::string text) {
    // Kept, it made the first header cell or option name differ from what it looks like in the message.
    if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
    return text;
}

std::string read_regular_file(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
    std::string text = read_regular_file_bytes(path, max_bytes, what);
    // UTF-16 (Windows editors' "Unicode"): said as such (a break-it review's grid read as the option
    // name '\xff\xfee\x00n...').
    if (text.compare(0, 2, "\xFF\xFE") == 0 || text.compare(0, 2, "\xFE\xFF") == 0)
        throw InputError(path + ": " + what + " is UTF-16 text (its first bytes are a UTF-16 byte order mark): save it as UTF-8");
    return without_utf8_bom(std::move(text));
}

std::string read_regular_file_bytes(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
    std::uint64_t size = 0;
    const int fd = open_checked(path, max_bytes, what, size);
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    std::string out;
    out.reserve(static_cast<std::size_t>(size));
    char buf[1 << 16];
    while (true) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const std::string why = std::strerror(errno);
            ::close(fd);
            throw InputError(path + ": cannot read " + what + ": " + why);
        }
        if (n == 0) break;
        out.append(buf, static_cast<std::size_t>(n));
        if (out.size() > max_bytes) {
            ::close(fd);
            throw InputError(path + ": " + what + " grew beyond the limit of " + std::to_string(max_bytes) +
                             " bytes while being read");
        }
    }
    ::close(fd);
    return out;
}

}  // namespace l2d
