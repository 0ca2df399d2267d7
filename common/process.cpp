#include "common/process.h"

#include "common/error.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace l2d {
namespace {

/// Points `fd` of the child at `path` (or leaves it when path is null); false when it cannot.
bool redirect(int fd, const char* path, int flags) {
    if (!path) return true;
    const int file = open(path, flags, 0644);
    if (file < 0) return false;
    dup2(file, fd);
    close(file);
    return true;
}

/// fork; in the parent returns the child's pid (throws InternalError when fork fails), in the
/// child returns 0 after the conventions every child gets: killed with its parent, SIGINT,
/// SIGTERM, SIGHUP and SIGPIPE at their defaults (an ignored signal would stay ignored across
/// exec; a forked function would otherwise keep the parent's handlers, common/signals.h).
pid_t fork_child() {
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw InternalError("fork failed: " + std::string(std::strerror(errno)));
    if (pid > 0) return pid;
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
    return 0;
}

/// fork + exec. The child's stdout goes to `out_fd` when it is >= 0 (stderr then to /dev/null),
/// else to `log_path` when it is not null (stderr too, unless `err_path` is not null), else stays
/// the parent's. Everything the child touches is prepared before fork, so the child calls only
/// async-signal-safe functions.
pid_t fork_exec(const std::vector<std::string>& args, const char* log_path, bool append, const char* err_path,
                int out_fd) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int log_flags = O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC);
    const pid_t pid = fork_child();
    if (pid > 0) return pid;
    const int in = open("/dev/null", O_RDONLY);
    if (in < 0) _exit(126);
    dup2(in, STDIN_FILENO);
    close(in);
    if (out_fd >= 0) {
        const int null_err = open("/dev/null", O_WRONLY);
        if (null_err < 0) _exit(126);
        dup2(out_fd, STDOUT_FILENO);
        dup2(null_err, STDERR_FILENO);
        close(out_fd);
        close(null_err);
    } else {
        if (!redirect(STDOUT_FILENO, log_path, log_flags)) _exit(126);
        if (err_path) {
            if (!redirect(STDERR_FILENO, err_path, O_WRONLY | O_CREAT | O_TRUNC)) _exit(126);
        } else if (log_path) {
            dup2(STDOUT_FILENO, STDERR_FILENO);
        }
    }
    execvp(argv[0], argv.data());
    _exit(127);
}

/// Threads of this process (the entries of /proc/self/task), or -1 when it cannot be read.
int thread_count() {
    std::error_code ec;
    int n = 0;
    for (auto it = std::filesystem::directory_iterator("/proc/self/task", ec); !ec && it != std::filesystem::directory_iterator();
         it.increment(ec))
        ++n;
    return ec ? -1 : n;
}

}  // namespace

pid_t start_function(const std::function<int()>& body, const std::string& log_path) {
    const int threads = thread_count();
    if (threads < 0) throw InternalError("start_function: cannot count this process's threads (/proc/self/task)");
    if (threads != 1)
        throw InternalError("start_function: the process has " + std::to_string(threads) +
                            " threads; a forked child would inherit only one of them");
    std::cout.flush();
    std::cerr.flush();
    const pid_t pid = fork_child();
    if (pid > 0) return pid;
    if (!redirect(STDIN_FILENO, "/dev/null", O_RDONLY)) _exit(126);
    if (!redirect(STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC)) _exit(126);
    dup2(STDOUT_FILENO, STDERR_FILENO);
    int code = 2;
    try {
        code = body();
    } catch (const Error& e) {  // its own exit code (input 2, internal 1, interrupted 128 + signal)
        std::cerr << e.what() << "\n";
        code = e.exit_code();
    } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
    } catch (...) {
        std::cerr << "unknown exception\n";
    }
    std::cout.flush();
    std::cerr.flush();
    _exit(code);  // no atexit handlers or static destructors of the parent's copy
}

pid_t start_process(const ProcessSpec& spec) {
    return fork_exec(spec.argv, spec.log_path.empty() ? nullptr : spec.log_path.c_str(), spec.append_log,
                     spec.stderr_path.empty() ? nullptr : spec.stderr_path.c_str(), -1);
}

ProcessStatus process_status(int wait_status) {
    ProcessStatus s;
    if (WIFEXITED(wait_status)) s.exit_code = WEXITSTATUS(wait_status);
    if (WIFSIGNALED(wait_status)) s.signal = WTERMSIG(wait_status);
    return s;
}

ProcessStatus wait_process(pid_t pid) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
        if (errno != EINTR) throw InternalError("waitpid failed: " + std::string(std::strerror(errno)));
    }
    return process_status(status);
}

int run_process(const ProcessSpec& spec) { return wait_process(start_process(spec)).code(); }

std::string capture_output(const std::vector<std::string>& argv) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) return "";
    pid_t pid = 0;
    try {
        pid = fork_exec(argv, nullptr, false, nullptr, fds[1]);
    } catch (const InternalError&) {
        close(fds[0]);
        close(fds[1]);
        return "";
    }
    close(fds[1]);
    std::string text;
    char buf[4096];
    ssize_t n = 0;
    while ((n = read(fds[0], buf, sizeof buf)) != 0) {
        if (n < 0) {
            if (errno == EINTR) continue;
            break;
        }
        text.append(buf, static_cast<std::size_t>(n));
    }
    close(fds[0]);
    wait_process(pid);
    return text;
}

std::string find_program(const std::string& program) {
    const auto runnable = [](const std::string& path) {
        struct stat st {};
        return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
    };
    if (program.empty()) return "";
    if (program.find('/') != std::string::npos) return runnable(program) ? program : "";
    const char* path_env = std::getenv("PATH");
    const std::string path = path_env ? path_env : "/usr/local/bin:/usr/bin:/bin";
    std::size_t begin = 0;
    while (begin <= path.size()) {
        const std::size_t end = std::min(path.find(':', begin), path.size());
        const std::string dir = end > begin ? path.substr(begin, end - begin) : ".";  // an empty entry is "."
        const std::string candidate = dir + "/" + program;
        if (runnable(candidate)) return candidate;
        begin = end + 1;
    }
    return "";
}

std::string first_error_line(const std::string& path) {
    std::ifstream in(path);
    std::string line, first;
    while (std::getline(in, line)) {
        if (first.empty()) first = line;
        if (line.find("rror") != std::string::npos) return line;
    }
    return first;
}

}  // namespace l2d
