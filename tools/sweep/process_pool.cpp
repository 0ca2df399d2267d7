#include "tools/sweep/process_pool.h"

#include "common/error.h"
#include "common/process.h"
#include "common/signals.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <chrono>
#include <map>
#include <thread>

namespace l2d::sweep {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
    std::size_t tag;
    Clock::time_point started;
};
using RunningMap = std::map<pid_t, Running>;

ChildResult result_of(int status, std::size_t tag, Clock::time_point started) {
    ChildResult r;
    r.tag = tag;
    const ProcessStatus ps = process_status(status);
    r.exit_code = ps.exit_code;
    r.signal = ps.signal;
    r.seconds = std::chrono::duration<double>(Clock::now() - started).count();
    return r;
}

/// Sends every running child SIGTERM (SIGKILL to those still running after kChildGraceSeconds)
/// and reaps them all, calling on_done for each when it is given.
void stop_children(RunningMap& running, const std::function<void(const ChildResult&)>* on_done) {
    for (const auto& [pid, r] : running) kill(pid, SIGTERM);
    const auto kill_at = Clock::now() + std::chrono::seconds(kChildGraceSeconds);
    bool killed = false;
    while (!running.empty()) {
        int status = 0;
        const pid_t pid = waitpid(-1, &status, WNOHANG);
        if (pid < 0 && errno != EINTR) break;  // ECHILD: none left
        if (pid > 0) {
            auto it = running.find(pid);
            if (it == running.end()) continue;
            const Running r = it->second;
            running.erase(it);
            if (on_done) (*on_done)(result_of(status, r.tag, r.started));
            continue;
        }
        if (!killed && Clock::now() >= kill_at) {
            for (const auto& [p, r] : running) kill(p, SIGKILL);
            killed = true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
}

/// The pool's loop: starts and reaps children until the jobs run out or a signal interrupts.
void start_and_reap(int workers, RunningMap& running, const std::function<std::optional<ChildJob>()>& next,
                    const std::function<void(const ChildResult&)>& on_done) {
    bool exhausted = false;
    while (true) {
        while (!l2d::interrupt_signal() && !exhausted && static_cast<int>(running.size()) < workers) {
            std::optional<ChildJob> job = next();
            if (!job) {
                exhausted = true;
                break;
            }
            if (job->body && !job->argv.empty()) throw InternalError("ChildJob: both a program and a function");
            const pid_t pid = job->body ? start_function(job->body, job->log_path) : start_process({job->argv, job->log_path});
            running[pid] = {job->tag, Clock::now()};
        }
        if (l2d::interrupt_signal() || running.empty()) return;
        int status = 0;
        // Polled rather than blocking: a signal that lands between the check above and a blocking
        // waitpid would not interrupt it, and the sweep would notice only when a child ends.
        const pid_t pid = waitpid(-1, &status, WNOHANG);
        if (pid == 0 || (pid < 0 && errno == EINTR)) {
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
            continue;
        }
        if (pid < 0) throw InternalError("waitpid failed: " + std::string(strerror(errno)));
        auto it = running.find(pid);
        if (it == running.end()) continue;
        const Running r = it->second;
        running.erase(it);
        on_done(result_of(status, r.tag, r.started));
    }
}

}  // namespace

ProcessPool::ProcessPool(int workers) : workers_(workers < 1 ? 1 : workers) {}

bool ProcessPool::run(const std::function<std::optional<ChildJob>()>& next,
                      const std::function<void(const ChildResult&)>& on_done) {
    const InterruptScope interrupts;  // nested in the command's own scope when it has one
    // (l2d::interrupt_signal() below is the process's flag, not this class's member of that name.)
    interrupt_signal_ = 0;
    RunningMap running;
    try {
        start_and_reap(workers_, running, next, on_done);
    } catch (...) {  // next, a spawn, on_done or waitpid threw: no child outlives the call
        stop_children(running, nullptr);
        throw;
    }
    if (!l2d::interrupt_signal()) return true;
    interrupt_signal_ = l2d::interrupt_signal();
    stop_children(running, &on_done);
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
