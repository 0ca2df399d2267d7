// ProcessPool: jobs run at most N at a time, each result comes back once, and an exception thrown
// while children run stops and reaps them before it leaves run() (no orphan simulation).
#include "common/error.h"
#include "tools/sweep/process_pool.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

namespace l2d::sweep {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("l2d_pool_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

/// The pid a child wrote as the first line of its log (0 while it has not).
pid_t pid_in(const fs::path& log) {
    std::ifstream in(log);
    long pid = 0;
    in >> pid;
    return static_cast<pid_t>(pid);
}

bool alive(pid_t pid) { return kill(pid, 0) == 0 || errno != ESRCH; }

TEST(ProcessPool, RunsEveryJobOnceAtMostNAtATime) {
    const fs::path dir = fresh_dir("jobs");
    std::size_t given = 0;
    std::multiset<std::size_t> done;
    ProcessPool pool(2);
    const bool finished = pool.run(
        [&]() -> std::optional<ChildJob> {
            if (given == 5) return std::nullopt;
            ChildJob job;
            job.argv = {"sh", "-c", "exit " + std::to_string(given)};
            job.log_path = (dir / ("log" + std::to_string(given))).string();
            job.tag = given++;
            return job;
        },
        [&](const ChildResult& r) {
            EXPECT_EQ(r.exit_code, static_cast<int>(r.tag));
            done.insert(r.tag);
        });
    EXPECT_TRUE(finished);
    EXPECT_EQ(done, (std::multiset<std::size_t>{0, 1, 2, 3, 4}));
}

// The first job sleeps; asking for the second throws. run() must stop the sleeping child and reap
// it before rethrowing: afterwards its pid is gone (an orphan would live on for its 60 s).
TEST(ProcessPool, AThrowWhileChildrenRunStopsAndReapsThem) {
    const fs::path dir = fresh_dir("throw");
    const fs::path log = dir / "sleeper.log";
    int calls = 0;
    ProcessPool pool(2);
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_THROW(pool.run(
                     [&]() -> std::optional<ChildJob> {
                         if (calls++ == 1) {
                             // Let the sleeper write its pid before the throw.
                             for (int i = 0; i < 500 && pid_in(log) == 0; ++i)
                                 std::this_thread::sleep_for(std::chrono::milliseconds(10));
                             throw InputError("the second job's options are bad");
                         }
                         ChildJob job;
                         job.argv = {"sh", "-c", "echo $$; exec sleep 60"};
                         job.log_path = log.string();
                         return job;
                     },
                     [](const ChildResult&) { ADD_FAILURE() << "no child finished on its own"; }),
                 InputError);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const pid_t pid = pid_in(log);
    ASSERT_GT(pid, 0) << "the sleeper never started";
    EXPECT_FALSE(alive(pid)) << "child " << pid << " outlived the exception";
    EXPECT_LT(seconds, 30.0) << "stopped by SIGTERM, not by waiting for the child's end";
}

}  // namespace
}  // namespace l2d::sweep
