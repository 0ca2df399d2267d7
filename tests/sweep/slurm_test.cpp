// learn2drive sweep --emit slurm.
// SlurmScripts (no cluster needed): the emitted scripts' chunking, throttle, cluster options and
// set-up lines, the submit script run against a stand-in sbatch, one array task run by hand, and
// one test per rejected option.
// OneNodeSlurm: on a one-node Slurm cluster (../shared/reference/slurm-single-node.md): starts
// munged (if not running), slurmctld and slurmd with a configuration of their own (SLURM_CONF in
// the test's directory, own ports, state and pid files), submits the emitted job arrays in chunks
// with the cluster options, waits for them and the merge job, and compares with a local run of
// the same grid. Skips when Slurm is not installed (tools/install-deps.sh installs it) or cannot
// be started. Stops what it started.
#include "common/process.h"
#include "tests/bridge/test_util.h"
#include "tests/sweep/sweep_test_util.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <regex>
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

/// `learn2drive sweep --emit slurm` on `grid_text` with `extra` options into a fresh DIR.
struct Emitted {
    fs::path dir;
    l2d::test::CliResult result;
    std::string array, merge, submit;
};
Emitted emit_slurm(const std::string& name, const std::string& grid_text, const std::vector<std::string>& extra) {
    Emitted e;
    const fs::path base = fs::absolute(fresh_dir(name));
    write_text(base / "grid.in", grid_text);
    e.dir = base / "out";
    std::vector<std::string> args = {"sweep", "--grid", (base / "grid.in").string(), "--out", e.dir.string(), "--emit", "slurm"};
    args.insert(args.end(), extra.begin(), extra.end());
    e.result = run_cli(args);
    if (e.result.exit_code == 0) {
        e.array = read_file(e.dir / "sweep.slurm");
        e.merge = read_file(e.dir / "sweep-merge.slurm");
        e.submit = read_file(e.dir / "sweep-submit.sh");
    }
    return e;
}

int count(const std::string& text, const std::string& part) {
    int n = 0;
    for (auto at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
    return n;
}

const std::string k1200Points = "engine = euler\nduration = 1\nseed = 1..1200\n";

TEST(SlurmScripts, ArraysAreChunkedBelowMaxArraySize) {
    // 1,200 points: Slurm's default MaxArraySize (1001) refuses --array=0-1199.
    const Emitted e = emit_slurm("slurm-chunks", k1200Points, {});
    ASSERT_EQ(e.result.exit_code, 0) << e.result.err;
    EXPECT_NE(e.array.find("#SBATCH --array=0-999\n"), std::string::npos) << e.array;
    EXPECT_NE(e.array.find("--point \"$((offset + SLURM_ARRAY_TASK_ID))\""), std::string::npos) << e.array;
    const std::string script = (e.dir / "sweep.slurm").string();
    EXPECT_NE(e.submit.find("--array=0-999 '" + script + "' 0)"), std::string::npos) << e.submit;
    EXPECT_NE(e.submit.find("--array=0-199 '" + script + "' 1000)"), std::string::npos) << e.submit;
    EXPECT_EQ(count(e.submit, "--array="), 2) << e.submit;
    EXPECT_EQ(count(e.submit, "--dependency=afterany:\"$j\""), 0) << "no chaining without a throttle";
    EXPECT_NE(e.submit.find("--dependency=afterany$ids '" + (e.dir / "sweep-merge.slurm").string() + "'"), std::string::npos);
    EXPECT_NE(e.result.out.find("2 job array(s)"), std::string::npos) << e.result.out;
    for (const char* f : {"sweep.slurm", "sweep-merge.slurm"})
        EXPECT_EQ(sh("bash -n " + (e.dir / f).string()), 0) << f;
    EXPECT_EQ(sh("sh -n " + (e.dir / "sweep-submit.sh").string()), 0);
}

TEST(SlurmScripts, ThrottleAndClusterOptionsAndSetupLines) {
    const Emitted e = emit_slurm("slurm-options", k1200Points,
                                 {"--slurm-max-array", "500", "--slurm-throttle", "8", "--slurm-time", "1-02:00:00",
                                  "--slurm-mem", "2G", "--slurm-partition", "short", "--slurm-account", "proj-42",
                                  "--slurm-setup", "module load sumo/1.15", "--slurm-setup", "source /opt/env.sh",
                                  "--binary", "/opt/learn2drive/bin/learn2drive"});
    ASSERT_EQ(e.result.exit_code, 0) << e.result.err;
    // Not on this machine: accepted (the nodes may have it), but said.
    EXPECT_NE(e.result.err.find("note: --binary /opt/learn2drive/bin/learn2drive does not exist on this machine"),
              std::string::npos) << e.result.err;
    EXPECT_NE(e.array.find("#SBATCH --array=0-499%8\n"), std::string::npos) << e.array;
    EXPECT_EQ(count(e.submit, "--array=0-499%8 "), 2) << e.submit;
    EXPECT_EQ(count(e.submit, "--array=0-199%8 "), 1) << e.submit;
    // Throttled: each array waits for the one before (at most 8 tasks over the whole sweep).
    EXPECT_EQ(count(e.submit, "--dependency=afterany:\"$j\""), 2) << e.submit;
    for (const std::string* script : {&e.array, &e.merge}) {
        for (const char* line : {"#SBATCH --time=1-02:00:00\n", "#SBATCH --mem=2G\n", "#SBATCH --partition=short\n",
                                 "#SBATCH --account=proj-42\n", "\nmodule load sumo/1.15\nsource /opt/env.sh\nset -euo pipefail\n",
                                 "'/opt/learn2drive/bin/learn2drive' sweep --grid "})
            EXPECT_NE(script->find(line), std::string::npos) << line << " missing in\n" << *script;
        // The set-up lines come after every #SBATCH line (sbatch stops reading directives at the first command).
        EXPECT_LT(script->rfind("#SBATCH"), script->find("module load")) << *script;
    }
}

TEST(SlurmScripts, SubmitScriptSubmitsEveryChunkThenTheMerge) {
    // A stand-in sbatch on PATH records its arguments and answers with job ids 101, 102, ...
    const Emitted e = emit_slurm("slurm-submit", small_grid(3, 2, 5), {"--slurm-max-array", "5", "--slurm-throttle", "2"});
    ASSERT_EQ(e.result.exit_code, 0) << e.result.err;
    const fs::path bin = e.dir.parent_path() / "bin", calls = e.dir.parent_path() / "calls.txt";
    fs::create_directories(bin);
    write_text(bin / "sbatch", "#!/bin/sh\necho \"$*\" >> '" + calls.string() + "'\nn=$(wc -l < '" + calls.string() +
                                   "')\necho \"$((100 + n));cluster\"\n");
    fs::permissions(bin / "sbatch", fs::perms::owner_all);
    const fs::path log = e.dir.parent_path() / "submit.log";
    ASSERT_EQ(sh("PATH=" + bin.string() + ":$PATH sh " + (e.dir / "sweep-submit.sh").string() + " --qos=test > " +
                 log.string() + " 2>&1"), 0) << read_file(log);
    const std::string script = (e.dir / "sweep.slurm").string();
    EXPECT_EQ(read_file(calls),
              "--parsable --qos=test --array=0-4%2 " + script + " 0\n"
              "--parsable --qos=test --dependency=afterany:101 --array=0-4%2 " + script + " 5\n"
              "--parsable --qos=test --dependency=afterany:102 --array=0-1%2 " + script + " 10\n"
              "--parsable --qos=test --dependency=afterany:101:102:103 " + (e.dir / "sweep-merge.slurm").string() + "\n");
    EXPECT_NE(read_file(log).find("points 10..11: job array 103"), std::string::npos) << read_file(log);
    EXPECT_NE(read_file(log).find("results.csv: job 104"), std::string::npos) << read_file(log);
}

// A break-it review: `sweep-submit.sh --wait` (the README's use) passed --wait to every sbatch, so
// each array was submitted only once the one before had ended (1,200 points: 1,000 tasks, then
// 200). --wait now goes to the merge's sbatch alone. The stand-in sbatch also interrupts its whole
// process group (the script's, under setsid) at the first call, as a Ctrl-C then would: the other
// arrays and the merge are submitted all the same.
TEST(SlurmScripts, SubmitWaitsForTheMergeAloneAndAnInterruptLeavesNoArrayUnsubmitted) {
    const Emitted e = emit_slurm("slurm-submit-wait", small_grid(3, 2, 5), {"--slurm-max-array", "5"});
    ASSERT_EQ(e.result.exit_code, 0) << e.result.err;
    const fs::path bin = e.dir.parent_path() / "bin", calls = e.dir.parent_path() / "calls.txt";
    fs::create_directories(bin);
    write_text(bin / "sbatch", "#!/bin/sh\necho \"$*\" >> '" + calls.string() + "'\nn=$(wc -l < '" + calls.string() +
                                   "')\nif [ \"$n\" = 1 ]; then kill -s INT 0; sleep 0.2; fi\necho \"$((100 + n));cluster\"\n");
    fs::permissions(bin / "sbatch", fs::perms::owner_all);
    const fs::path log = e.dir.parent_path() / "submit.log";
    ASSERT_EQ(sh("PATH=" + bin.string() + ":$PATH setsid -w sh " + (e.dir / "sweep-submit.sh").string() +
                 " --wait --qos=test > " + log.string() + " 2>&1"), 0) << read_file(log) << read_file(calls);
    const std::string script = (e.dir / "sweep.slurm").string();
    EXPECT_EQ(read_file(calls),
              "--parsable --qos=test --array=0-4 " + script + " 0\n"
              "--parsable --qos=test --array=0-4 " + script + " 5\n"
              "--parsable --qos=test --array=0-1 " + script + " 10\n"
              "--parsable --wait --qos=test --dependency=afterany:101:102:103 " + (e.dir / "sweep-merge.slurm").string() + "\n");
    EXPECT_NE(read_file(log).find("results.csv: job 104"), std::string::npos) << read_file(log);
}

TEST(SlurmScripts, ArrayTaskRunsPointOffsetPlusTaskId) {
    // What a node does for task 1 of the chunk at offset 5: point 6 (bash, no Slurm needed).
    const Emitted e = emit_slurm("slurm-task", small_grid(3, 2, 5), {"--slurm-max-array", "5"});
    ASSERT_EQ(e.result.exit_code, 0) << e.result.err;
    const fs::path log = e.dir.parent_path() / "task.log";
    ASSERT_EQ(sh("SLURM_ARRAY_TASK_ID=1 bash " + (e.dir / "sweep.slurm").string() + " 5 > " + log.string() + " 2>&1"), 0)
        << read_file(log);
    const auto list = run_cli({"sweep", "--grid", (e.dir / "grid.txt").string(), "--list"});
    ASSERT_EQ(list.exit_code, 0) << list.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(list.out, m, std::regex("\n6 ([0-9a-f]{16}) "))) << list.out;
    EXPECT_EQ(finished_points(e.dir), std::vector<std::string>{m[1].str()});
}

TEST(SlurmScripts, BadOptionsNameTheOptionAndExit2) {
    const std::string grid = "engine = euler\nseed = 1..3\n";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--slurm-time", "1h"}, "--slurm-time: '1h'"},
        {{"--slurm-mem", "2GB"}, "--slurm-mem: '2GB'"},
        {{"--slurm-partition", "a b"}, "--slurm-partition: 'a b'"},
        {{"--slurm-account", "x;rm"}, "--slurm-account: 'x;rm'"},
        {{"--slurm-setup", "a\nb"}, "--slurm-setup: "},
        // A break-it review: the scripts were written, and `bash -n` refused them.
        {{"--slurm-setup", "echo \"unterminated"},
         "--slurm-setup: 'echo \"unterminated' is not valid shell (bash -n refuses it: line 1: unexpected EOF"},
        {{"--slurm-setup", "module load sumo", "--slurm-setup", "fi"}, "--slurm-setup: 'fi' is not valid shell"},
        {{"--slurm-max-array", "0"}, "--slurm-max-array: must be >= 1"},
        {{"--slurm-throttle", "-1"}, "--slurm-throttle: must be >= 0"},
        {{"--binary", "bin/learn2drive"}, "--binary: must be an absolute path"},
        {{"--binary", "/tmp"}, "--binary: /tmp is a directory"},
        // Issue 13 point 2: a worker count is a process count (100,000 would fork that many).
        {{"--workers", "100000"}, "--workers: 100000 processes is above the limit of 1024 processes"},
    };
    for (const auto& [extra, message] : cases) {
        const Emitted e = emit_slurm("slurm-bad", grid, extra);
        EXPECT_EQ(e.result.exit_code, 2) << extra[0];
        EXPECT_EQ(e.result.err.find('\n'), e.result.err.size() - 1) << "one line: " << e.result.err;
        EXPECT_NE(e.result.err.find(message), std::string::npos) << e.result.err;
        EXPECT_FALSE(fs::exists(e.dir / "sweep.slurm")) << extra[0];
    }
    // Set-up lines that parse only together (an `if` over three) are the scripts' own text: accepted.
    const Emitted together = emit_slurm("slurm-setup-if", grid, {"--slurm-setup", "if [ -r /etc/profile ]; then",
                                                                  "--slurm-setup", ". /etc/profile", "--slurm-setup", "fi"});
    ASSERT_EQ(together.result.exit_code, 0) << together.result.err;
    // bash -n runs no shopt line, so extglob patterns after one were refused (a review of the check).
    const Emitted extglob = emit_slurm("slurm-setup-extglob", grid, {"--slurm-setup", "shopt -s extglob", "--slurm-setup", "ls @(a|b) || true"});
    EXPECT_EQ(extglob.result.exit_code, 0) << extglob.result.err;
    if (!l2d::find_program("bash").empty()) {
        EXPECT_EQ(sh("bash -n " + (together.dir / "sweep.slurm").string()), 0) << together.array;
    }
    const fs::path base = fs::absolute(fresh_dir("slurm-bad-emit"));
    write_text(base / "grid.in", grid);
    const auto r = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", (base / "out").string(), "--emit",
                            "parallel", "--slurm-time", "10"});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("--slurm-time: only with --emit slurm"), std::string::npos) << r.err;
    // An --out whose path the #SBATCH lines cannot hold: exit 2 with nothing written (a break-it
    // review found grid.txt, points/ and slurm/ in it).
    const fs::path quoted = base / "it's \"q\" dir";
    const auto q = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", quoted.string(), "--emit", "slurm"});
    EXPECT_EQ(q.exit_code, 2) << q.err;
    EXPECT_NE(q.err.find("cannot be written into the #SBATCH lines"), std::string::npos) << q.err;
    EXPECT_FALSE(fs::exists(quoted)) << "a refused --emit slurm wrote into " << quoted;
    // A '\\' turns off sbatch's %A and %a in --output (sbatch(1)): every task would write one log.
    const fs::path backslash = base / "a\\b";
    const auto b = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", backslash.string(), "--emit", "slurm"});
    EXPECT_EQ(b.exit_code, 2) << b.err;
    EXPECT_NE(b.err.find("holds '\"', '\\' or a line break cannot be written"), std::string::npos) << b.err;
    EXPECT_FALSE(fs::exists(backslash));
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

TEST_F(OneNodeSlurm, ChunkedJobArraysThenMergeJobEqualLocalRun) {
    const fs::path base = fresh_dir("slurm-sweep");
    const fs::path grid = fs::absolute(base / "grid.in");
    write_text(grid, small_grid(3, 2, 30));  // 12 points
    // The cluster's sweep folder has a space: the #SBATCH --output lines are quoted.
    const fs::path local = fs::absolute(base / "local"), cluster = fs::absolute(base / "cluster dir");
    ASSERT_EQ(run_cli({"sweep", "--grid", grid.string(), "--out", local.string()}).exit_code, 0);

    // 12 points in arrays of at most 5 (5 + 5 + 2), at most 2 tasks at once, with every cluster
    // option this node accepts (RealMemory is 1 MB here, so --mem 1M).
    const auto e = run_cli({"sweep", "--grid", grid.string(), "--out", cluster.string(), "--emit", "slurm",
                            "--slurm-max-array", "5", "--slurm-throttle", "2", "--slurm-time", "00:10:00",
                            "--slurm-mem", "1M", "--slurm-partition", "debug", "--slurm-setup", "echo l2d-setup-ran",
                            "--slurm-setup", "export L2D_SETUP_VAR=1"});
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const fs::path log = base / "submit.log";
    const int rc = sh("sh '" + (cluster / "sweep-submit.sh").string() + "' --wait > " + log.string() + " 2>&1");
    ASSERT_EQ(rc, 0) << read_file(log) << tail(dir_ / "log/slurmctld.log");
    const std::string submitted = read_file(log);
    for (const char* chunk : {"points 0..4: job array ", "points 5..9: job array ", "points 10..11: job array ",
                              "results.csv: job "})
        EXPECT_NE(submitted.find(chunk), std::string::npos) << submitted;

    int task_logs = 0, merge_logs = 0;
    for (const auto& f : fs::directory_iterator(cluster / "slurm")) {
        const std::string name = f.path().filename().string();
        if (name.rfind("merge-", 0) == 0) {
            ++merge_logs;
        } else {
            ++task_logs;
            EXPECT_NE(read_file(f.path()).find("l2d-setup-ran"), std::string::npos) << name;
        }
    }
    EXPECT_EQ(task_logs, 12) << "one output file per array task";
    EXPECT_EQ(merge_logs, 1);
    // The merge job wrote results.csv; it equals the local sweep's.
    EXPECT_EQ(read_file(cluster / "results.csv"), read_file(local / "results.csv"));
    for (const auto& id : finished_points(local))
        EXPECT_EQ(read_file(cluster / "points" / id / "timeseries.csv"), read_file(local / "points" / id / "timeseries.csv"))
            << id;
    EXPECT_TRUE(temp_dirs(cluster).empty());
}

}  // namespace
}  // namespace l2d::sweep_test
