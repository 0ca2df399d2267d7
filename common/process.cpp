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
#include <fstream>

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
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw InternalError("fork failed: " + std::string(std::strerror(errno)));
    if (pid > 0) return pid;
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the parent died before prctl
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);  // an ignored signal would stay ignored across exec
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

}  // namespace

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
