// An exclusive lock between processes, held through a lock file (`run --out DIR`'s
// "<parent>/.<name>.lock", a sweep's "DIR/.sweep.lock").
//
// FileLock::try_take(path) opens `path` (creating an empty file) and takes flock(LOCK_EX | LOCK_NB)
// on it. The holder removes the file while it still holds the lock (~FileLock), so that no lock
// file stays behind after a finished or failed command. A process that opened the file before it
// was removed would then hold a lock on a file no longer at `path`, which is no lock: after flock,
// try_take checks that `path` still names the file it locked (device and inode) and otherwise
// opens it anew. The kernel releases the lock on any exit of the process; after a SIGKILL the empty
// file stays and the next taker reuses it.
#pragma once

#include <optional>
#include <string>

namespace l2d {

class FileLock {
public:
    /// The lock, or nullopt when another process holds it. Throws OutputError
    /// (`error_prefix` + "<errno text>"; by default "cannot lock PATH: ") when the file cannot be
    /// created or locked.
    static std::optional<FileLock> try_take(std::string path, const std::string& error_prefix = "");

    FileLock(FileLock&& other) noexcept;
    FileLock& operator=(FileLock&& other) noexcept;
    FileLock(const FileLock&) = delete;
    FileLock& operator=(const FileLock&) = delete;
    /// Removes the lock file, then releases the lock.
    ~FileLock();

    const std::string& path() const { return path_; }

private:
    FileLock(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
    void release() noexcept;

    std::string path_;
    int fd_ = -1;
};

}  // namespace l2d
