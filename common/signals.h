// Clean interrupts for long commands (sweep, calibrate, reproduce; `run` may use the same): SIGINT,
// SIGTERM and SIGHUP set a flag instead of killing the process, the command notices the flag at
// its next check, throws Interrupted, and the exception unwinds through the RAII owners of its
// temporaries (AtomicFile, TempPath below), which remove them. main() prints one line
// ("interrupted by SIGTERM") and exits 128 + signal, the shell's convention.
//
// How to use it in a command:
//   InterruptScope interrupts;     // first thing: installs the handlers for the scope's lifetime
//   TempPath work(dir);            // any temporary file or folder: removed when the scope unwinds
//   for (...) { throw_if_interrupted(); ...one bounded piece of work... }
// - The handler only stores the signal number (async-signal-safe); nothing is done in it.
// - The handlers are installed without SA_RESTART, so a blocking system call (waitpid, read,
//   sleep) returns EINTR: a loop around one must check interrupt_signal() when it sees EINTR.
// - Child processes are not signalled by this facility: whoever started them must stop them
//   (tools/sweep/process_pool.h sends SIGTERM, then SIGKILL after kChildGraceSeconds).
// - Worker threads check interrupt_signal() themselves and return; the thread that joins them
//   then calls throw_if_interrupted().
// - Scopes nest (a pool inside a command): the outermost installs, the last to go restores the
//   previous dispositions. An interrupt belongs to the outermost scope active when it arrived:
//   inside it every later check throws (a command's remaining work stops too), and the flag is
//   cleared when that scope ends, so that a library caller that caught Interrupted from one
//   l2d::run() can start another (a review: every later run in the process threw at once).
#pragma once

#include "error.h"

#include <filesystem>
#include <string>

namespace l2d {

/// The first of SIGINT, SIGTERM, SIGHUP received while a scope was active, or 0.
int interrupt_signal();

/// "SIGINT", "SIGTERM", "SIGHUP", "SIGKILL", "SIGSEGV", "SIGABRT", "SIGBUS", "SIGFPE", "SIGILL" or "signal N".
std::string signal_name(int sig);

/// The command was interrupted: exit code 128 + signal.
class Interrupted : public Error {
public:
    explicit Interrupted(int sig) : Error("interrupted by " + signal_name(sig), 128 + sig), signal_(sig) {}
    int signal() const { return signal_; }

private:
    int signal_;
};

/// Throws Interrupted when a signal has been received.
void throw_if_interrupted();

/// Installs the SIGINT/SIGTERM/SIGHUP handlers for its lifetime (nestable, see above).
class InterruptScope {
public:
    InterruptScope();
    ~InterruptScope();
    InterruptScope(const InterruptScope&) = delete;
    InterruptScope& operator=(const InterruptScope&) = delete;
};

/// A temporary file or directory owned by this object: removed (recursively) by the destructor
/// unless release() was called (it was renamed into place, or is the result).
class TempPath {
public:
    explicit TempPath(std::filesystem::path path) : path_(std::move(path)) {}
    ~TempPath();
    TempPath(const TempPath&) = delete;
    TempPath& operator=(const TempPath&) = delete;
    const std::filesystem::path& path() const { return path_; }
    void release() { path_.clear(); }

private:
    std::filesystem::path path_;
};

/// The folder for temporaries: $TMPDIR when it is set and not empty, else /tmp. Throws InputError
/// naming TMPDIR when it is not an existing folder (std::filesystem::temp_directory_path's
/// "filesystem error: temp_directory_path: No such file or directory" was an internal error).
std::filesystem::path temp_folder();

/// Creates a fresh directory "<parent>/<prefix>XXXXXX" (mkdtemp); throws OutputError.
std::filesystem::path make_temp_dir(const std::filesystem::path& parent, const std::string& prefix);

/// A process's own scratch directory "<parent>/<prefix><pid>-XXXXXX", after first removing the
/// folders "<prefix><pid'>-*" in parent that a process of this user left when it was killed
/// (SIGKILL, a crash: nothing of its own could remove them) and that is gone now (kill(pid', 0)
/// fails with ESRCH). Folders of live processes, of other users or of other names are left alone.
std::filesystem::path make_scratch_dir(const std::filesystem::path& parent, const std::string& prefix);

/// This machine's host name with '-' and '.' as '_' ("host" when it has none): for the names of
/// work folders on a filesystem other hosts may share, whose pids mean nothing here (a sweep's
/// point folders, a command's figure staging folder).
std::string short_host_name();

}  // namespace l2d
