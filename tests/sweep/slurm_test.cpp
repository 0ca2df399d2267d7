// learn2drive sweep on a one-node Slurm cluster (../shared/reference/slurm-single-node.md):
// starts munged (if not running), slurmctld and slurmd with a configuration of their own
// (SLURM_CONF in the test's directory, own ports, state and pid files), submits the emitted job
// array, waits for it, merges, and compares with a local run of the same grid. Skips when Slurm
// is not installed (tools/install-deps.sh installs it) or cannot be started. Stops what it started.
#include "tests/bridge/test_util.h"
#include "tests/sweep/sweep_test_util.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

namespace l2d::sweep_test {
namespace {
namespace fs = std::filesystem;
using l2d::test::fresh_dir;
using l2d::test::read_file;
using l2d::test::run_cli;
using l2d::test::write_text;

int sh(const std::string& cmd) {
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
}

std::string tail(const fs::path& p) {
    const std::string s = read_file(p);
    return s.size() > 1500 ? s.substr(s.size() - 1500) : s;
}

/// Stops a daemon by its pid file and waits (at most 10 s) for it to go.
void stop_by_pid_file(const fs::path& pid_file) {
    const std::string text = read_file(pid_file);
    const pid_t pid = static_cast<pid_t>(std::atol(text.c_str()));
    if (pid <= 1) return;
    kill(pid, SIGTERM);
    for (int i = 0; i < 100 && kill(pid, 0) == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

class OneNodeSlurm : public ::testing::Test {
protected:
    void SetUp() override {
        for (const char* p : {"/usr/sbin/slurmctld", "/usr/sbin/slurmd", "/usr/bin/sbatch", "/usr/bin/sinfo", "/usr/sbin/munged"})
            if (!fs::exists(p))
                GTEST_SKIP() << p << " is not installed: Slurm test skipped (tools/install-deps.sh installs "
                                     "slurmctld slurmd slurm-client munge)";
        if (geteuid() != 0) GTEST_SKIP() << "starting slurmctld/slurmd/munged needs root: Slurm test skipped";
        dir_ = fs::absolute(fresh_dir("slurm-cluster"));
        fs::create_directories(dir_ / "state");
        fs::create_directories(dir_ / "spool");
        fs::create_directories(dir_ / "log");
        if (sh("munge -n 2>/dev/null | unmunge > /dev/null 2>&1") != 0) {
            if (!fs::exists("/etc/munge/munge.key"))
                GTEST_SKIP() << "/etc/munge/munge.key is missing (create it with mungekey): Slurm test skipped";
            sh("mkdir -p /run/munge && chown munge:munge /run/munge && chmod 755 /run/munge");
            if (sh("runuser -u munge -- /usr/sbin/munged") != 0 || sh("munge -n | unmunge > /dev/null 2>&1") != 0)
                GTEST_SKIP() << "munged cannot start: Slurm test skipped";
            started_munged_ = true;
        }
        char host[256] = {};
        gethostname(host, sizeof host - 1);
        std::string h = host;
        h = h.substr(0, h.find('.'));
        const int port = 26817 + static_cast<int>(getpid() % 500) * 2;
        const std::string d = dir_.string();
        write_text(dir_ / "slurm.conf",
                   "ClusterName=l2dtest\nSlurmctldHost=" + h + "\nAuthType=auth/munge\nSlurmUser=root\nSlurmdUser=root\n"
                   "SlurmctldPort=" + std::to_string(port) + "\nSlurmdPort=" + std::to_string(port + 1) + "\n"
                   "StateSaveLocation=" + d + "/state\nSlurmdSpoolDir=" + d + "/spool\n"
                   "SlurmctldPidFile=" + d + "/slurmctld.pid\nSlurmdPidFile=" + d + "/slurmd.pid\n"
                   "SlurmctldLogFile=" + d + "/log/slurmctld.log\nSlurmdLogFile=" + d + "/log/slurmd.log\n"
                   "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\nSelectType=select/cons_tres\n"
                   "SelectTypeParameters=CR_Core\nJobAcctGatherType=jobacct_gather/none\n"
                   "AccountingStorageType=accounting_storage/none\nMpiDefault=none\nReturnToService=2\n"
                   "NodeName=" + h + " CPUs=" + std::to_string(std::max(1u, std::thread::hardware_concurrency())) +
                   " State=UNKNOWN\nPartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP\n");
        setenv("SLURM_CONF", (dir_ / "slurm.conf").c_str(), 1);
        if (sh("/usr/sbin/slurmctld") != 0) GTEST_SKIP() << "slurmctld cannot start: " << tail(dir_ / "log/slurmctld.log");
        started_ctld_ = true;
        if (sh("/usr/sbin/slurmd") != 0) GTEST_SKIP() << "slurmd cannot start: " << tail(dir_ / "log/slurmd.log");
        started_slurmd_ = true;
        for (int i = 0; i < 60; ++i) {
            if (sh("sinfo -h -o %T 2>/dev/null | grep -q idle") == 0) return;
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
        }
        GTEST_SKIP() << "the Slurm node did not become idle within 30 s: " << tail(dir_ / "log/slurmctld.log");
    }
    void TearDown() override {
        if (started_slurmd_) stop_by_pid_file(dir_ / "slurmd.pid");
        if (started_ctld_) stop_by_pid_file(dir_ / "slurmctld.pid");
        if (started_munged_) stop_by_pid_file("/run/munge/munged.pid");
        unsetenv("SLURM_CONF");
    }
    fs::path dir_;
    bool started_munged_ = false, started_ctld_ = false, started_slurmd_ = false;
};

TEST_F(OneNodeSlurm, JobArrayThenMergeEqualsLocalRun) {
    const fs::path base = fresh_dir("slurm-sweep");
    const fs::path grid = fs::absolute(base / "grid.in");
    write_text(grid, small_grid(3, 2, 30));  // 12 points
    const fs::path local = fs::absolute(base / "local"), cluster = fs::absolute(base / "cluster");
    ASSERT_EQ(run_cli({"sweep", "--grid", grid.string(), "--out", local.string()}).exit_code, 0);

    const auto e = run_cli({"sweep", "--grid", grid.string(), "--out", cluster.string(), "--emit", "slurm"});
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const fs::path log = base / "sbatch.log";
    const int rc = sh("sbatch --wait " + (cluster / "sweep.slurm").string() + " > " + log.string() + " 2>&1");
    ASSERT_EQ(rc, 0) << read_file(log) << tail(dir_ / "log/slurmctld.log");
    EXPECT_NE(read_file(log).find("Submitted batch job"), std::string::npos) << read_file(log);
    EXPECT_EQ(std::distance(fs::directory_iterator(cluster / "slurm"), fs::directory_iterator{}), 12)
        << "one output file per array task";

    const auto m = run_cli({"sweep", "--grid", grid.string(), "--out", cluster.string(), "--merge"});
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_EQ(read_file(cluster / "results.csv"), read_file(local / "results.csv"));
    for (const auto& id : finished_points(local))
        EXPECT_EQ(read_file(cluster / "points" / id / "timeseries.csv"), read_file(local / "points" / id / "timeseries.csv"))
            << id;
    EXPECT_TRUE(temp_dirs(cluster).empty());
}

}  // namespace
}  // namespace l2d::sweep_test
