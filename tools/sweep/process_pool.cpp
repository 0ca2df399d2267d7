#include "tools/sweep/process_pool.h"

#include "common/error.h"
#include "common/process.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <chrono>
#include <map>

namespace l2d::sweep {
namespace {

volatile sig_atomic_t g_interrupt = 0;

void on_signal(int sig) { g_interrupt = sig; }

/// Installs the interrupt handlers for its lifetime (no SA_RESTART: waitpid returns EINTR).
class InterruptGuard {
public:
    InterruptGuard() {
        g_interrupt = 0;
        struct sigaction sa {};
        sa.sa_handler = on_signal;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, &old_int_);
        sigaction(SIGTERM, &sa, &old_term_);
    }
    ~InterruptGuard() {
        sigaction(SIGINT, &old_int_, nullptr);
        sigaction(SIGTERM, &old_term_, nullptr);
    }

private:
    struct sigaction old_int_ {}, old_term_ {};
};

using Clock = std::chrono::steady_clock;

ChildResult result_of(int status, std::size_t tag, Clock::time_point started) {
    ChildResult r;
    r.tag = tag;
    const ProcessStatus ps = process_status(status);
    r.exit_code = ps.exit_code;
    r.signal = ps.signal;
    r.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return r;
}

}  // namespace

ProcessPool::ProcessPool(int workers) : workers_(workers < 1 ? 1 : workers) {}

bool ProcessPool::run(const std::function<std::optional<ChildJob>()>& next,
                      const std::function<void(const ChildResult&)>& on_done) {
    InterruptGuard guard;
    interrupt_signal_ = 0;
    struct Running {
        std::size_t tag;
        Clock::time_point started;
    };
    std::map<pid_t, Running> running;
    bool exhausted = false;
    while (true) {
        while (!g_interrupt && !exhausted && static_cast<int>(running.size()) < workers_) {
            std::optional<ChildJob> job = next();
            if (!job) {
                exhausted = true;
                break;
            }
            running[start_process({job->argv, job->log_path})] = {job->tag, Clock::now()};
        }
        if (g_interrupt || running.empty()) break;
        int status = 0;
        const pid_t pid = waitpid(-1, &status, 0);
        if (pid < 0) {
            if (errno == EINTR) continue;
            throw InternalError("waitpid failed: " + std::string(strerror(errno)));
        }
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const Running r = it->second;
        running.erase(it);
        on_done(result_of(status, r.tag, r.started));
    }
    if (!g_interrupt) return true;
    interrupt_signal_ = g_interrupt;
    for (const auto& [pid, r] : running) kill(pid, SIGTERM);
    for (const auto& [pid, r] : running) {
        int status = 0;
        while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
        }
        on_done(result_of(status, r.tag, r.started));
    }
    return false;
}

ChildResult run_child(const ChildJob& job) {
    ProcessPool pool(1);
    bool given = false;
    ChildResult result;
    pool.run(
        [&]() -> std::optional<ChildJob> {
            if (given) return std::nullopt;
            given = true;
            return job;
        },
        [&](const ChildResult& r) { result = r; });
    return result;
}

}  // namespace l2d::sweep
