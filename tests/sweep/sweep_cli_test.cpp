// learn2drive sweep end to end: malformed grid files, resuming after SIGKILL and SIGINT, one point
// per task (--point) plus --merge, the emitted GNU parallel and Slurm scripts, failing points.
#include "common/signals.h"
#include "tests/bridge/test_util.h"
#include "tests/sweep/sweep_test_util.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

namespace l2d::sweep_test {
namespace {
namespace fs = std::filesystem;
using l2d::test::fresh_dir;
using l2d::test::read_file;
using l2d::test::run_cli;
using l2d::test::write_text;

/// The manifest without what differs between identical runs: times and the work-directory paths.
std::string manifest_without_times(const fs::path& path) {
    std::istringstream in(read_file(path));
    std::string line, out;
    while (std::getline(in, line))
        if (line.find("_time\"") == std::string::npos && line.find("\"config\"") == std::string::npos &&
            line.find("\"out\"") == std::string::npos)
            out += line + '\n';
    return out;
}

constexpr int kPhis = 3, kSeeds = 2;  // x 2 platoon sizes = 12 points
constexpr double kDurationS = 60;

/// The uninterrupted reference sweep, run once for the suite.
class SweepCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        // Per process: ctest runs every TEST of this suite as its own process, possibly at once.
        base_ = fresh_dir("sweep-reference-" + std::to_string(::getpid()));
        grid_ = base_ / "grid.in";
        write_text(grid_, small_grid(kPhis, kSeeds, kDurationS));
        reference_ = base_ / "out";
        const auto r = run_cli({"sweep", "--grid", grid_.string(), "--out", reference_.string(), "--workers", "2"});
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    static fs::path base_, grid_, reference_;

    /// Same results, point by point, as the reference (manifests differ in their times only).
    static void expect_same_as_reference(const fs::path& dir) {
        EXPECT_EQ(read_file(dir / "results.csv"), read_file(reference_ / "results.csv"));
        auto a = finished_points(dir), b = finished_points(reference_);
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        ASSERT_EQ(a, b);
        for (const auto& id : a)
            for (const char* f : {"summary.csv", "timeseries.csv", "point.cfg"})
                EXPECT_EQ(read_file(dir / "points" / id / f), read_file(reference_ / "points" / id / f)) << id << '/' << f;
        for (const auto& id : a)
            EXPECT_EQ(manifest_without_times(dir / "points" / id / "manifest.json"),
                      manifest_without_times(reference_ / "points" / id / "manifest.json"));
        EXPECT_TRUE(temp_dirs(dir).empty());
    }
};
fs::path SweepCli::base_, SweepCli::grid_, SweepCli::reference_;

TEST_F(SweepCli, ReferenceHasOneRowPerPointAndVehicle) {
    EXPECT_EQ(finished_points(reference_).size(), 12u);
    const std::string results = read_file(reference_ / "results.csv");
    EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 1 + 6 * (5 + 6));
    EXPECT_EQ(results.rfind("point,point_id,engine,lead-profile,duration,controller,vehicles,phi,seed,outcome,vehicle,role,", 0), 0u);
    for (const auto& id : finished_points(reference_))
        for (const char* f : {"summary.csv", "timeseries.csv", "manifest.json", "point.cfg", "run.log"})
            EXPECT_TRUE(fs::exists(reference_ / "points" / id / f)) << id << '/' << f;
    // Each point's manifest names the point's own folder, not the temporary one it ran in.
    for (const auto& id : finished_points(reference_)) {
        const std::string m = read_file(reference_ / "points" / id / "manifest.json");
        const std::string dir = (reference_ / "points" / id).string();
        EXPECT_NE(m.find("\"out\": \"" + dir + "\""), std::string::npos) << m;
        EXPECT_NE(m.find("\"config\": \"" + dir + "/point.cfg\""), std::string::npos) << m;
        EXPECT_EQ(m.find(".tmp-"), std::string::npos) << m;
        EXPECT_EQ(m.find("record-dir"), std::string::npos) << m;
    }
}

TEST_F(SweepCli, RerunSkipsFinishedPoints) {
    const auto r = run_cli({"sweep", "--grid", grid_.string(), "--out", reference_.string(), "--progress", "lines"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("12 points, 12 already done, running 0"), std::string::npos) << r.err;
}

// A resume skipped a finished point whatever had happened to its inputs: a break-it review edited
// the route file of a sweep's sumocfg (2400 -> 600 veh/h) and the re-run said "0 run, 9 skipped"
// with the old results. Each point's run now records its inputs' checksums (inputs.sum) and a
// resume re-runs the points whose inputs changed, naming the file; the others stay skipped.
TEST(SweepInputs, AResumeReRunsThePointsWhoseInputFileChanged) {
    const fs::path dir = fresh_dir("sweep-inputs");
    fs::create_directories(dir);
    const std::string source = std::string(L2D_SOURCE_DIR) + "/data/lead_profiles/synthetic_smooth.csv";
    fs::copy_file(source, dir / "lead_a.csv");
    fs::copy_file(source, dir / "lead_b.csv");
    write_text(dir / "grid.in", "engine = sumo\nduration = 20\nvehicles = 5\nseed = 1, 2\nlead-profile = " +
                                    (dir / "lead_a.csv").string() + ", " + (dir / "lead_b.csv").string() + "\n");
    const std::vector<std::string> args{"sweep", "--grid", (dir / "grid.in").string(), "--out", (dir / "out").string()};
    const auto first = run_cli(args);
    ASSERT_EQ(first.exit_code, 0) << first.err;
    const std::string before = read_file(dir / "out" / "results.csv");
    const auto again = run_cli(args);
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.err.find("4 points, 4 already done, running 0"), std::string::npos) << again.err;
    EXPECT_FALSE(fs::exists(dir / "out" / ".sweep.lock"));  // removed when the sweep ends (common/file_lock.h)
    // The same profile with a trailing newline: the points of lead_b must run again, those of
    // lead_a not; --merge leaves them out until then.
    std::string text = read_file(dir / "lead_b.csv");
    text += "\n";
    write_text(dir / "lead_b.csv", text);
    std::vector<std::string> merge_args = args;
    merge_args.push_back("--merge");
    const auto merge = run_cli(merge_args);
    EXPECT_EQ(merge.exit_code, 1) << merge.err;
    EXPECT_NE(merge.err.find("changed since the point ran): not merged"), std::string::npos) << merge.err;
    const auto resumed = run_cli(args);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.err.find("input " + (dir / "lead_b.csv").string() + " changed since the point ran"), std::string::npos)
        << resumed.err;
    EXPECT_NE(resumed.err.find("4 points, 2 already done, running 2"), std::string::npos) << resumed.err;
    EXPECT_EQ(read_file(dir / "out" / "results.csv"), before) << "same content (a trailing newline), same results";
    for (const auto& id : finished_points(dir / "out"))
        EXPECT_EQ(read_file(dir / "out" / "points" / id / "inputs.sum").rfind("l2d-run-inputs 1\n", 0), 0u) << id;
    // The commit record covers the point's subfolders (it listed the top level only): an edited
    // network/ file makes the point fail its check and run again.
    const std::string id = finished_points(dir / "out").front();
    const fs::path routes = dir / "out" / "points" / id / "network" / "platoon.rou.xml";
    ASSERT_TRUE(fs::exists(routes));
    write_text(routes, read_file(routes) + "<!-- edited -->\n");
    const auto checked = run_cli(args);
    ASSERT_EQ(checked.exit_code, 0) << checked.err;
    EXPECT_NE(checked.err.find("network/platoon.rou.xml: "), std::string::npos) << checked.err;
    EXPECT_NE(checked.err.find("4 points, 3 already done, running 1"), std::string::npos) << checked.err;
}

// A resume kept a point whose sumocfg's road had changed through a file that inputs.sum did not
// list (a break-it review: a vType file its route file included, edited from accel 2.6 to 0.8 and
// maxSpeed 40 to 15, gave "0 run, 4 skipped" and mean speeds of 25.6 m/s where a fresh sweep gave
// 14.3; likewise a sumocfg's weight-files). Now what the route and additional files include, the
// sumocfg's other input files and --sumo-arg's input files are the run's inputs too.
TEST(SweepInputs, AResumeReRunsThePointsWhenAFileTheSumocfgIncludesOrNamesChanged) {
    const fs::path dir = fresh_dir("sweep-includes");
    const fs::path src = fs::path(L2D_SOURCE_DIR) / "tests" / "bridge" / "sumo_cutin";
    fs::create_directories(dir / "types");
    const std::string net = "netconvert --node-files " + (src / "cutin.nod.xml").string() + " --edge-files " +
                            (src / "cutin.edg.xml").string() + " --connection-files " + (src / "cutin.con.xml").string() +
                            " --output-file " + (dir / "n.net.xml").string() + " --no-warnings true > /dev/null 2>&1";
    ASSERT_EQ(std::system(net.c_str()), 0);
    write_text(dir / "types" / "vt.xml", R"(<routes><vType id="car" accel="2.6" decel="4.5" length="5" maxSpeed="16"/></routes>)");
    write_text(dir / "r.rou.xml", R"(<routes><include href="types/vt.xml"/>
    <flow id="f" type="car" from="a" to="b" begin="0" end="20" vehsPerHour="1200" departLane="best"/></routes>)");
    write_text(dir / "w.xml", R"(<meandata><interval begin="0" end="100"><edge id="a" traveltime="10"/></interval></meandata>)");
    write_text(dir / "w2.xml", R"(<meandata><interval begin="0" end="100"><edge id="b" traveltime="10"/></interval></meandata>)");
    write_text(dir / "road.sumocfg", R"(<configuration><input><net-file value="n.net.xml"/><route-files value="r.rou.xml"/>
        <weight-files value="w.xml"/></input><time><end value="40"/><step-length value="0.1"/></time></configuration>)");
    write_text(dir / "grid.in", "sumocfg = " + (dir / "road.sumocfg").string() + "\nno-timeseries = true\nseed = 1, 2\n");
    const std::vector<std::string> args{"sweep", "--grid", (dir / "grid.in").string(), "--out", (dir / "out").string()};
    const auto first = run_cli(args);
    ASSERT_EQ(first.exit_code, 0) << first.err;
    const std::string before = read_file(dir / "out" / "results.csv");
    write_text(dir / "types" / "vt.xml", R"(<routes><vType id="car" accel="0.8" decel="4.5" length="5" maxSpeed="8"/></routes>)");
    const auto included = run_cli(args);
    ASSERT_EQ(included.exit_code, 0) << included.err;
    EXPECT_NE(included.err.find("input " + (dir / "types" / "vt.xml").string() + " changed since the point ran"), std::string::npos)
        << included.err;
    EXPECT_NE(included.err.find("2 points, 0 already done, running 2"), std::string::npos) << included.err;
    EXPECT_NE(read_file(dir / "out" / "results.csv"), before) << "slower cars, same results";
    write_text(dir / "w.xml", R"(<meandata><interval begin="0" end="100"><edge id="a" traveltime="99"/></interval></meandata>)");
    const auto weights = run_cli(args);
    ASSERT_EQ(weights.exit_code, 0) << weights.err;
    EXPECT_NE(weights.err.find("input " + (dir / "w.xml").string() + " changed since the point ran"), std::string::npos)
        << weights.err;
    // A weight file given through --sumo-arg (each spelling, SUMO's synonym "weights" too) is an
    // input of the run as well.
    const std::vector<std::vector<std::string>> spellings{{"--sumo-arg=--weight-files=" + (dir / "w2.xml").string()},
                                                          {"--sumo-arg=--weights=" + (dir / "w2.xml").string()},
                                                          {"--sumo-arg=-w", "--sumo-arg=" + (dir / "w2.xml").string()}};
    for (std::size_t k = 0; k < spellings.size(); ++k) {
        const fs::path run_out = dir / ("run" + std::to_string(k));
        std::vector<std::string> run{"run", "--sumocfg", (dir / "road.sumocfg").string(), "--no-timeseries", "--out", run_out.string()};
        run.insert(run.end(), spellings[k].begin(), spellings[k].end());
        const auto r = run_cli(run);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string sums = read_file(run_out / "inputs.sum");
        for (const char* name : {"w2.xml", "w.xml", "types/vt.xml", "r.rou.xml"})
            EXPECT_NE(sums.find((dir / name).string() + "\n"), std::string::npos) << name << " not in\n" << sums;
    }
    // With a relative --out, a point's manifest records its --config as an absolute path, as a plain
    // run does, and the spelling as given in paths_as_given (a break-it review: it was relative, so
    // a manifest depended on how the sweep was launched).
    const std::string cmd = "cd '" + dir.string() + "' && '" + std::string(L2D_CLI) + "' sweep --grid grid.in --out rel > rel.log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir / "rel.log");
    for (const auto& id : finished_points(dir / "rel")) {
        const std::string manifest = read_file(dir / "rel" / "points" / id / "manifest.json");
        EXPECT_NE(manifest.find("\"config\": \"" + (dir / "rel" / "points" / id / "point.cfg").string() + "\""), std::string::npos)
            << manifest;
    }
}

// A break-it review: a sweep resumed from another folder, whose relative lead.csv had half the
// speeds, said "0 run, 2 skipped" and kept the first folder's results. A point whose relative file
// value now resolves to another file is re-run, and a merge from there leaves it out.
TEST(SweepInputs, AResumeFromAnotherFolderReRunsPointsWhoseRelativeFilesDiffer) {
    const fs::path base = fresh_dir("sweep-cwd");
    const std::string source = std::string(L2D_SOURCE_DIR) + "/data/lead_profiles/synthetic_smooth.csv";
    for (const char* sub : {"a", "b"}) {
        fs::create_directories(base / sub);
        fs::copy_file(source, base / sub / "lead.csv");
        write_text(base / sub / "grid.in", "engine = euler\nduration = 5\nlead-profile = lead.csv\nseed = 1, 2\n");
    }
    write_text(base / "b" / "lead.csv", read_file(base / "b" / "lead.csv") + "\n");  // another file, same data
    const auto sweep_in = [&](const char* sub, const std::string& extra) {
        const std::string cmd = "cd '" + (base / sub).string() + "' && '" + std::string(L2D_CLI) +
                                "' sweep --grid grid.in --out '" + (base / "out").string() + "' --progress lines" + extra +
                                " > '" + (base / "log").string() + "' 2>&1";
        const int status = std::system(cmd.c_str());
        return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(base / "log")};
    };
    const auto [first_code, first] = sweep_in("a", "");
    ASSERT_EQ(first_code, 0) << first;
    // A point's manifest names its final folder, never the work folder it ran in (a README review:
    // paths_as_given.config named points/.tmp-...).
    for (const auto& id : finished_points(base / "out"))
        EXPECT_EQ(read_file(base / "out" / "points" / id / "manifest.json").find(".tmp-"), std::string::npos) << id;
    const auto [same_code, same] = sweep_in("a", "");
    EXPECT_EQ(same_code, 0) << same;
    EXPECT_NE(same.find("2 points, 2 already done, running 0"), std::string::npos) << same;
    const auto [merge_code, merge] = sweep_in("b", " --merge");
    EXPECT_EQ(merge_code, 1) << merge;
    EXPECT_NE(merge.find("input lead.csv is " + (base / "b" / "lead.csv").string() + " here, the point ran with " +
                         (base / "a" / "lead.csv").string()),
              std::string::npos)
        << merge;
    // From a folder without lead.csv, a resume, a job-array task and a merge each refuse, exit 2,
    // and touch nothing (a break-it review: the resume removed both finished points, failed to
    // re-run them, and the merge then emptied results.csv).
    fs::create_directories(base / "c");
    fs::copy_file(base / "a" / "grid.in", base / "c" / "grid.in");
    const std::string results = read_file(base / "out" / "results.csv");
    const std::vector<std::string> points = finished_points(base / "out");
    ASSERT_EQ(points.size(), 2u);
    // (A whole-grid resume stops earlier: no point of its grid would run, lead.csv being absent.)
    for (const std::string extra : {"", " --point 1", " --merge"}) {
        const auto [code, text] = sweep_in("c", extra);
        EXPECT_EQ(code, 2) << extra << ": " << text;
        if (extra.empty()) {
            EXPECT_NE(text.find("grid.in: no point of the grid would run (e.g. point 0 ("), std::string::npos) << text;
            EXPECT_NE(text.find("lead.csv: cannot open lead profile"), std::string::npos) << text;
            EXPECT_EQ(finished_points(base / "out"), points);
            continue;
        }
        EXPECT_NE(text.find("input lead.csv is not found here (" + (base / "c" / "lead.csv").string() +
                            "), the point ran with " + (base / "a" / "lead.csv").string()),
                  std::string::npos) << extra << ": " << text;
        EXPECT_NE(text.find(extra == " --point 1" ? "; the finished result is kept and nothing was changed"
                                                   : "(and 1 more point(s) so); the finished results are kept and nothing was changed"),
                  std::string::npos) << extra << ": " << text;
        EXPECT_EQ(finished_points(base / "out"), points) << extra;
        EXPECT_EQ(read_file(base / "out" / "results.csv"), results) << extra;
    }
    // An absolute input gone since the points ran: the same.
    write_text(base / "a" / "grid.abs", "engine = euler\nduration = 5\nlead-profile = " + (base / "a" / "lead.csv").string() +
                                            "\nseed = 1, 2\n");
    const std::string abs_cmd = "cd '" + (base / "a").string() + "' && '" + std::string(L2D_CLI) + "' sweep --grid grid.abs --out '" +
                                (base / "abs").string() + "' > '" + (base / "log").string() + "' 2>&1";
    ASSERT_EQ(std::system(abs_cmd.c_str()), 0) << read_file(base / "log");
    fs::rename(base / "a" / "lead.csv", base / "a" / "lead.moved");
    const std::string task_cmd = "cd '" + (base / "a").string() + "' && '" + std::string(L2D_CLI) +
                                 "' sweep --grid grid.abs --point 0 --out '" + (base / "abs").string() + "' > '" +
                                 (base / "log").string() + "' 2>&1";
    EXPECT_NE(std::system(task_cmd.c_str()), 0);
    EXPECT_NE(read_file(base / "log").find("input " + (base / "a" / "lead.csv").string() + " is gone since the point ran"),
              std::string::npos) << read_file(base / "log");
    EXPECT_EQ(finished_points(base / "abs").size(), 2u);
    fs::rename(base / "a" / "lead.moved", base / "a" / "lead.csv");
    const auto [moved_code, moved] = sweep_in("b", "");
    EXPECT_EQ(moved_code, 0) << moved;
    EXPECT_NE(moved.find("2 points, 0 already done, running 2"), std::string::npos) << moved;
}

// A review of the change: after a reinstall into another prefix, the shipped lead profile a point
// had read was "gone", so the resume and the merge were refused though the new install has the
// same file. A file the point's values do not name is re-run as a changed input, as before.
TEST(SweepInputs, AShippedFileGoneAfterAReinstallIsReRunNotRefused) {
    const fs::path base = fresh_dir("sweep-reinstall");
    for (const char* sub : {"lead_profiles", "models", "idm_params"}) {
        fs::create_directories(base / "d1" / sub);
        fs::copy(fs::path(L2D_SOURCE_DIR) / "data" / sub, base / "d1" / sub, fs::copy_options::recursive);
    }
    write_text(base / "grid.in", "engine = euler\nduration = 2\nseed = 1, 2\n");
    const auto sweep_with = [&](const char* data) {
        const std::string cmd = "L2D_DATA_DIR='" + (base / data).string() + "' '" + std::string(L2D_CLI) + "' sweep --grid '" +
                                (base / "grid.in").string() + "' --out '" + (base / "out").string() + "' --progress lines > '" +
                                (base / "log").string() + "' 2>&1";
        const int status = std::system(cmd.c_str());
        return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(base / "log")};
    };
    const auto [first_code, first] = sweep_with("d1");
    ASSERT_EQ(first_code, 0) << first;
    fs::rename(base / "d1", base / "d2");
    const auto [code, text] = sweep_with("d2");
    EXPECT_EQ(code, 0) << text;
    EXPECT_NE(text.find("is gone since the point ran; re-running it"), std::string::npos) << text;
    EXPECT_NE(text.find("2 points, 0 already done, running 2"), std::string::npos) << text;
}

class SweepKill : public SweepCli, public ::testing::WithParamInterface<int> {};

TEST_P(SweepKill, MidwayKillLosesNothingAndResumeMatchesUninterrupted) {
    const int sig = GetParam();
    const fs::path dir = fresh_dir(std::string("sweep-kill-") + strsignal(sig)) / "out";
    Child c = start_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--workers", "2"}, dir.parent_path());
    ASSERT_GT(c.pid, 0);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (finished_points(dir).size() < 3 && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kill(c.pid, sig);
    const int code = c.wait();
    EXPECT_EQ(code, 128 + sig) << read_file(c.err);
    const auto done = finished_points(dir);
    EXPECT_GE(done.size(), 3u);
    EXPECT_LT(done.size(), 12u) << "the sweep finished before it could be killed; make the points longer";
    // Every finished point is whole; no half-written results.csv exists.
    for (const auto& id : done) {
        for (const char* f : {"summary.csv", "timeseries.csv", "point.cfg"})
            EXPECT_EQ(read_file(dir / "points" / id / f), read_file(reference_ / "points" / id / f)) << id << '/' << f;
        EXPECT_EQ(manifest_without_times(dir / "points" / id / "manifest.json"),
                  manifest_without_times(reference_ / "points" / id / "manifest.json"));
    }
    EXPECT_FALSE(fs::exists(dir / "results.csv"));
    if (sig != SIGKILL) {
        EXPECT_TRUE(temp_dirs(dir).empty()) << strsignal(sig) << " cleans its work directories";
        EXPECT_NE(read_file(c.err).find("interrupted"), std::string::npos) << read_file(c.err);
    }
    // The children die with the sweep (none keeps writing into DIR).
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    EXPECT_EQ(processes_mentioning(dir.string()), 0);

    const auto r = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--workers", "2"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find(std::to_string(done.size()) + " already done"), std::string::npos) << r.err;
    expect_same_as_reference(dir);
}

// Issue 13 point 4: SIGINT, SIGTERM and SIGHUP each end the sweep cleanly (exit 128 + signal,
// children stopped, work directories removed); SIGKILL loses nothing finished.
INSTANTIATE_TEST_SUITE_P(Signals, SweepKill, ::testing::Values(SIGKILL, SIGINT, SIGTERM, SIGHUP), [](const auto& p) {
    switch (p.param) {
        case SIGKILL: return "SIGKILL";
        case SIGINT: return "SIGINT";
        case SIGTERM: return "SIGTERM";
        default: return "SIGHUP";
    }
});

// Issue 13 F14: a finished point whose files were edited, truncated or deleted merged with exit 0
// (or made every later merge exit 2, never re-run). Now its commit record catches it: the merge
// leaves it out and says so (exit 1), the next sweep re-runs it and says so, and the result is the
// uninterrupted sweep's.
TEST_F(SweepCli, PointsFailingTheirChecksumAreReportedByMergeAndRerunByResume) {
    const fs::path dir = fresh_dir("sweep-checksum") / "out";
    fs::create_directories(dir.parent_path());
    fs::copy(reference_, dir, fs::copy_options::recursive);
    auto points = finished_points(dir);
    std::sort(points.begin(), points.end());
    ASSERT_EQ(points.size(), 12u);
    for (const auto& id : points) ASSERT_TRUE(fs::exists(dir / "points" / id / "commit.sum")) << id;
    const fs::path edited = dir / "points" / points[0] / "summary.csv";
    std::string text = read_file(edited);
    const auto digit = text.find_first_of("123456789", text.find('\n'));
    text[digit] = text[digit] == '9' ? '8' : static_cast<char>(text[digit] + 1);
    write_text(edited, text);                                                         // edited, same size
    fs::resize_file(dir / "points" / points[1] / "timeseries.csv", 100);              // truncated
    fs::remove(dir / "points" / points[2] / "summary.csv");                           // deleted
    fs::remove(dir / "points" / points[3] / "commit.sum");                            // no record (older sweep)
    const auto merge = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(merge.exit_code, 1) << merge.err;
    EXPECT_NE(merge.out.find("merged 8 of 12 points"), std::string::npos) << merge.out;
    for (const auto& [i, why] : std::vector<std::pair<int, std::string>>{
             {0, "summary.csv: checksum differs from the commit record"},
             {1, "timeseries.csv: size differs from the commit record"},
             {2, "summary.csv: missing"},
             {3, "no commit record"}})
        EXPECT_NE(merge.err.find("(" + points[i] + ") fails its check (" + why), std::string::npos) << i << "\n" << merge.err;
    EXPECT_EQ(std::count(merge.err.begin(), merge.err.end(), '\n'), 4) << merge.err;
    EXPECT_EQ(read_file(dir / "results.csv").find(points[0]), std::string::npos) << "a failing point is not merged";

    const auto resume = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--workers", "2", "--progress", "lines"});
    ASSERT_EQ(resume.exit_code, 0) << resume.err;
    for (int i = 0; i < 4; ++i)
        EXPECT_NE(resume.err.find("(" + points[i] + ") fails its check ("), std::string::npos) << resume.err;
    EXPECT_EQ(std::count_if(points.begin(), points.end(),
                            [&](const std::string& id) { return resume.err.find(id + ") fails its check") != std::string::npos; }),
              4);
    EXPECT_NE(resume.err.find("re-running it"), std::string::npos) << resume.err;
    EXPECT_NE(resume.err.find("12 points, 8 already done, running 4"), std::string::npos) << resume.err;
    expect_same_as_reference(dir);
    const auto again = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(again.exit_code, 0) << again.err;
    EXPECT_TRUE(again.err.empty()) << again.err;
}

TEST_F(SweepCli, OnePointPerTaskThenMergeEqualsLocalRun) {
    const fs::path dir = fresh_dir("sweep-points") / "out";
    for (int i = 11; i >= 0; --i) {
        const auto r = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--point", std::to_string(i)});
        ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    const auto again = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--point", "3"});
    EXPECT_EQ(again.exit_code, 0);
    const auto m = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    ASSERT_EQ(m.exit_code, 0) << m.err;
    EXPECT_NE(m.out.find("merged 12 of 12 points"), std::string::npos) << m.out;
    expect_same_as_reference(dir);
    const auto out_of_range = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--point", "12"});
    EXPECT_EQ(out_of_range.exit_code, 2);
    EXPECT_NE(out_of_range.err.find("--point: 12 is outside 0..11"), std::string::npos) << out_of_range.err;
}

TEST_F(SweepCli, MergeOfAnUnfinishedSweepReportsMissingPoints) {
    const fs::path dir = fresh_dir("sweep-partial") / "out";
    ASSERT_EQ(run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--point", "0"}).exit_code, 0);
    const auto m = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 1);
    EXPECT_NE(m.out.find("merged 1 of 12 points"), std::string::npos) << m.out;
    EXPECT_NE(m.err.find("11 point(s) not finished, e.g. point 1"), std::string::npos) << m.err;
    // A merge with a grid none of whose points ran here leaves results.csv as it was (it was
    // replaced by a header-only table); a folder that is not a sweep is named (found by a break-it
    // review: "results.csv: cannot open for writing").
    const std::string table = read_file(dir / "results.csv");
    const fs::path other = dir.parent_path() / "other.in";
    write_text(other, "engine = euler\nduration = 2\nseed = 101..103\n");
    const auto o = run_cli({"sweep", "--grid", other.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(o.exit_code, 1) << o.err;
    EXPECT_EQ(read_file(dir / "results.csv"), table);
    const auto none = run_cli({"sweep", "--grid", grid_.string(), "--out", (dir.parent_path() / "nothing").string(), "--merge"});
    EXPECT_EQ(none.exit_code, 2) << none.err;
    EXPECT_NE(none.err.find("is not a sweep folder (no points/ in it) to --merge"), std::string::npos) << none.err;
}

// A break-it review: after a sweep, `rm -rf DIR/points/*` (to free the disk, keeping the table) and
// a merge emptied results.csv, its only copy of the results. The earlier table is now kept as
// results.old.csv whenever the new one lacks rows it had, and the line says so.
TEST_F(SweepCli, AMergeThatDropsRowsKeepsTheEarlierTable) {
    const fs::path dir = fresh_dir("sweep-drop") / "out";
    fs::create_directories(dir);
    fs::copy(reference_, dir, fs::copy_options::recursive);
    const std::string table = read_file(dir / "results.csv");
    const auto ids = finished_points(dir);
    ASSERT_EQ(ids.size(), 12u);
    fs::remove_all(dir / "points" / ids[0]);
    auto m = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 1);
    EXPECT_NE(m.out.find("merged 11 of 12 points into " + (dir / "results.csv").string() + " (the earlier table, with rows " +
                         "or columns the new one has not, kept as " + (dir / "results.old.csv").string() + ")"),
              std::string::npos) << m.out;
    EXPECT_EQ(read_file(dir / "results.old.csv"), table);
    EXPECT_LT(read_file(dir / "results.csv").size(), table.size());
    for (const auto& id : ids) fs::remove_all(dir / "points" / id);
    fs::copy_file(reference_ / "results.csv", dir / "results.csv", fs::copy_options::overwrite_existing);
    m = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 1);
    EXPECT_NE(m.out.find("merged 0 of 12 points"), std::string::npos) << m.out;
    EXPECT_EQ(read_file(dir / "results.old.csv"), table);
    EXPECT_EQ(read_file(dir / "results.old.2.csv"), table) << "a second copy, the first kept";
    // A merge that loses no row keeps no copy.
    fs::remove(dir / "results.old.csv");
    m = run_cli({"sweep", "--grid", grid_.string(), "--out", reference_.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 0) << m.err;
    EXPECT_FALSE(fs::exists(reference_ / "results.old.csv"));
    // Nor does one that loses a column or a cell the user added (a break-it review: an annotated
    // results.csv was replaced with no copy): it is kept.
    const fs::path notes = fresh_dir("sweep-notes") / "out";
    fs::create_directories(notes);
    fs::copy(reference_, notes, fs::copy_options::recursive);
    std::string annotated;
    std::istringstream lines(table);
    for (std::string line; std::getline(lines, line);) annotated += line + (annotated.empty() ? ",note\n" : ",checked\n");
    write_text(notes / "results.csv", annotated);
    m = run_cli({"sweep", "--grid", grid_.string(), "--out", notes.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 0) << m.err;
    EXPECT_EQ(read_file(notes / "results.old.csv"), annotated);
    EXPECT_EQ(read_file(notes / "results.csv"), table);
}

// A break-it review swapped two points' folders: both passed their commit records, and the merge
// and a resume took each as the other (point 0's row labelled vehicles=3 had 4 vehicles). A
// folder whose point.cfg is of another point now fails its check: left out, then re-run.
TEST_F(SweepCli, SwappedPointFoldersFailTheirCheckAndAreReRun) {
    const fs::path dir = fresh_dir("sweep-swap") / "out";
    fs::create_directories(dir);
    fs::copy(reference_, dir, fs::copy_options::recursive);
    const auto ids = finished_points(dir);
    ASSERT_GE(ids.size(), 2u);
    const fs::path a = dir / "points" / ids[0], b = dir / "points" / ids[1], t = dir / "points" / "swap";
    fs::rename(a, t);
    fs::rename(b, a);
    fs::rename(t, b);
    const auto m = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 1);
    EXPECT_NE(m.err.find("point.cfg is not of the point its folder " + ids[0] + " is named after"), std::string::npos) << m.err;
    EXPECT_NE(m.out.find("merged 10 of 12 points"), std::string::npos) << m.out;
    const auto r = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("12 points, 10 already done, running 2"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(dir / "results.csv"), read_file(reference_ / "results.csv"));
}

// A break-it review: a point's folder replaced by a link to another point's run (`rm -rf
// points/A; ln -s B points/A`) was merged as A's results ("merged 6 of 6", exit 0); the link's
// point.cfg is B's and passes the check of the folder it resolves to. A resume and --point ran A.
TEST_F(SweepCli, AMergeLeavesOutAPointOfItsOwnRunWhoseFolderIsALinkToAnothers) {
    const fs::path dir = fresh_dir("sweep-merge-link") / "out";
    fs::create_directories(dir);
    fs::copy(reference_, dir, fs::copy_options::recursive);
    const auto ids = finished_points(dir);
    ASSERT_GE(ids.size(), 2u);
    fs::remove_all(dir / "points" / ids[0]);
    fs::create_directory_symlink(ids[1], dir / "points" / ids[0]);
    const auto m = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 1);
    EXPECT_NE(m.err.find("(" + ids[0] + ") fails its check (its folder is a link to another point's run (" + ids[1] +
                         "), but a run of its own in this grid): not merged"),
              std::string::npos) << m.err;
    EXPECT_NE(m.out.find("merged 11 of 12 points"), std::string::npos) << m.out;
    const auto r = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::is_symlink(dir / "points" / ids[0]));
    EXPECT_EQ(read_file(dir / "results.csv"), read_file(reference_ / "results.csv"));
}

// A break-it review: --merge took no lock, and merged (and wrote results.csv) while a local sweep
// of the same DIR ran, where a second sweep and --emit are refused as in use.
TEST_F(SweepCli, AMergeIsRefusedWhileALocalSweepOfDirRuns) {
    const fs::path dir = fresh_dir("sweep-merge-locked") / "out";
    fs::create_directories(dir);
    fs::copy(reference_, dir, fs::copy_options::recursive);
    fs::remove(dir / "results.csv");
    const int fd = ::open((dir / ".sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // this test plays the running sweep
    const auto locked = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    ::close(fd);
    EXPECT_EQ(locked.exit_code, 2) << locked.err;
    EXPECT_NE(locked.err.find(dir.string() + " is in use by another learn2drive sweep"), std::string::npos) << locked.err;
    EXPECT_EQ(std::count(locked.err.begin(), locked.err.end(), '\n'), 1) << locked.err;
    EXPECT_FALSE(fs::exists(dir / "results.csv"));
    const auto m = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--merge"});
    EXPECT_EQ(m.exit_code, 0) << m.err;
    EXPECT_EQ(read_file(dir / "results.csv"), read_file(reference_ / "results.csv"));
    EXPECT_FALSE(fs::exists(dir / ".sweep.lock")) << "removed when the merge ends";
}

// A break-it review: a job-array task killed with SIGKILL (a node failure, the OOM killer) left its
// work folder for good; only a local sweep removed such folders. A --point task removes those of
// this host's dead processes too, never another host's.
TEST_F(SweepCli, APointTaskRemovesWorkFoldersOfThisHostsKilledTasks) {
    const fs::path dir = fresh_dir("sweep-task-stale") / "out";
    ASSERT_EQ(run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--point", "0"}).exit_code, 0);
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ASSERT_GT(child, 0);
    ::waitpid(child, nullptr, 0);  // a pid that no longer runs
    const fs::path mine = dir / "points" / (".tmp-0123456789abcdef-" + l2d::short_host_name() + "-" + std::to_string(child) + "-0");
    const fs::path theirs = dir / "points" / (".tmp-0123456789abcdef-otherhost-" + std::to_string(child) + "-0");
    for (const fs::path& p : {mine, theirs}) write_text(p / "run.log", "killed\n");
    ASSERT_EQ(run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--point", "1"}).exit_code, 0);
    EXPECT_FALSE(fs::exists(mine));
    EXPECT_TRUE(fs::exists(theirs));
}

// A break-it review: `sweep --out .` in a folder of the user's own replaced its grid.txt and
// results.csv. A folder that is no sweep folder yet keeps them: exit 2, nothing written; the grid
// file itself as DIR/grid.txt is fine.
TEST_F(SweepCli, AFolderThatIsNoSweepKeepsItsOwnGridAndResults) {
    const fs::path dir = fresh_dir("sweep-foreign");
    write_text(dir / "results.csv", "my,own\n1,2\n");
    const auto r = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("is no sweep folder (no points/ in it) but holds " + (dir / "results.csv").string()), std::string::npos)
        << r.err;
    EXPECT_EQ(read_file(dir / "results.csv"), "my,own\n1,2\n");
    EXPECT_FALSE(fs::exists(dir / "points"));
    const fs::path own = fresh_dir("sweep-own-grid");
    fs::create_directories(own);
    fs::copy_file(grid_, own / "grid.txt");
    const auto e = run_cli({"sweep", "--grid", (own / "grid.txt").string(), "--out", own.string(), "--emit", "slurm"});
    EXPECT_EQ(e.exit_code, 0) << e.err;
}

// A break-it review: `engine = eulr` over six seeds started six runs, printed six messages and wrote
// DIR with twelve failure records. A grid none of whose points run is one message naming the grid,
// exit 2, nothing written; one with a runnable point runs as before
// (FailingPointsAreReportedKeptOutAndRetried).
TEST(SweepPlan, AGridNoPointOfWhichWouldRunIsRefusedBeforeAnythingIsWritten) {
    const fs::path base = fresh_dir("sweep-none-runs");
    fs::create_directories(base);
    write_text(base / "typo.txt", "engine = eulr\nduration = 2\nseed = 1..6\n");
    const auto r = run_cli({"sweep", "--grid", (base / "typo.txt").string(), "--out", (base / "out").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find((base / "typo.txt").string() + ": no point of the grid would run (e.g. point 0 ("), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("unknown engine 'eulr'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(base / "out"));
    // Emitted job scripts run elsewhere (on inputs an earlier job makes, or another --binary): the
    // same finding is a note, and the scripts are written (a review of the change).
    const auto e = run_cli({"sweep", "--grid", (base / "typo.txt").string(), "--out", (base / "out").string(), "--emit", "slurm"});
    EXPECT_EQ(e.exit_code, 0) << e.err;
    EXPECT_NE(e.err.find("note: " + (base / "typo.txt").string() + ": no point of the grid would run"), std::string::npos) << e.err;
    EXPECT_TRUE(fs::exists(base / "out" / "sweep.slurm"));
}

// The sweep folder's path has a space and a '$' (found by a break-it review: parallel re-parsed its
// command through a shell, so every point failed on "unexpected argument 'dir/grid.txt'").
TEST_F(SweepCli, EmittedGnuParallelScriptReproducesTheLocalRun) {
    const fs::path dir = fresh_dir("sweep-parallel") / "out dir $HOME";
    const auto e = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--emit", "parallel", "--workers", "2"});
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const std::string script = read_file(dir / "sweep-parallel.sh");
    EXPECT_NE(script.find("seq 0 11 | parallel -j 2 --halt never"), std::string::npos) << script;
    EXPECT_NE(script.find("--point {}"), std::string::npos) << script;
    EXPECT_NE(script.find("--merge"), std::string::npos) << script;
    if (!fs::exists("/usr/bin/parallel")) GTEST_SKIP() << "GNU parallel is not installed (tools/install-deps.sh installs it)";
    const int rc = std::system(("sh '" + (dir / "sweep-parallel.sh").string() + "' > '" + (dir.parent_path() / "log").string() + "' 2>&1").c_str());
    ASSERT_EQ(rc, 0) << read_file(dir.parent_path() / "log");
    expect_same_as_reference(dir);
    // --workers 0 (or none) leaves the job count to parallel on the node that runs the script.
    const fs::path any = fresh_dir("sweep-parallel-any") / "out";
    ASSERT_EQ(run_cli({"sweep", "--grid", grid_.string(), "--out", any.string(), "--emit", "parallel", "--workers", "0"}).exit_code, 0);
    EXPECT_NE(read_file(any / "sweep-parallel.sh").find("| parallel --halt never"), std::string::npos) << read_file(any / "sweep-parallel.sh");
}

TEST_F(SweepCli, EmittedSlurmScriptIsOneArrayTaskPerPoint) {
    const fs::path dir = fresh_dir("sweep-slurm-emit") / "out";
    const auto e = run_cli({"sweep", "--grid", grid_.string(), "--out", dir.string(), "--emit", "slurm"});
    ASSERT_EQ(e.exit_code, 0) << e.err;
    const std::string script = read_file(dir / "sweep.slurm");
    EXPECT_EQ(script.rfind("#!/bin/bash\n", 0), 0u);
    EXPECT_NE(script.find("#SBATCH --array=0-11\n"), std::string::npos) << script;
    EXPECT_NE(script.find("--point \"$((offset + SLURM_ARRAY_TASK_ID))\""), std::string::npos) << script;
    EXPECT_EQ(read_file(dir / "grid.txt"), read_file(grid_));
    EXPECT_TRUE(fs::is_directory(dir / "slurm"));
    // The tasks read the plan they were emitted for, DIR/grid-<hash>.txt: a later sweep of another
    // plan into DIR rewrites grid.txt, not that (a break-it review: a queued array's tasks 3-5 then
    // ran the other plan's points, or none).
    std::string plan;
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.path().filename().string().rfind("grid-", 0) == 0) plan = entry.path().string();
    ASSERT_FALSE(plan.empty());
    EXPECT_NE(script.find(fs::absolute(plan).lexically_normal().string()), std::string::npos) << script;
    EXPECT_EQ(read_file(plan), read_file(grid_));
    const fs::path other = dir.parent_path() / "other.in";
    write_text(other, "engine = euler\nduration = 2\nseed = 101..102\n");
    ASSERT_EQ(run_cli({"sweep", "--grid", other.string(), "--out", dir.string()}).exit_code, 0);
    EXPECT_EQ(read_file(dir / "grid.txt"), read_file(other));
    EXPECT_EQ(read_file(plan), read_file(grid_));
    const auto task = run_cli({"sweep", "--grid", plan, "--out", dir.string(), "--point", "11"});
    EXPECT_EQ(task.exit_code, 0) << task.err;
    // An emit while a local sweep holds DIR is refused.
    const int fd = ::open((dir / ".sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    const auto busy = run_cli({"sweep", "--grid", other.string(), "--out", dir.string(), "--emit", "slurm"});
    ::close(fd);
    EXPECT_NE(busy.exit_code, 0);
    EXPECT_NE(busy.err.find("is in use by another learn2drive sweep"), std::string::npos) << busy.err;
}

TEST_F(SweepCli, FailingPointsAreReportedKeptOutAndRetried) {
    const fs::path base = fresh_dir("sweep-failing");
    write_text(base / "grid.in", "engine = euler\nduration = 5\nlead-profile = " L2D_SOURCE_DIR
                                 "/data/lead_profiles/synthetic_smooth.csv\ncontroller = idm, no_such_controller\n");
    const auto r = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", (base / "out").string()});
    // Issue 13 F19: the point failed because run refused a grid value (exit 2), so the sweep exits
    // 2 too (it exited 1, an "internal error", before).
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("point 1 ("), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no_such_controller"), std::string::npos) << r.err;
    // README: the error line names the kept log (it named only the point's id).
    const auto log_at = r.err.find("(log: ");
    ASSERT_NE(log_at, std::string::npos) << r.err;
    const std::string log = r.err.substr(log_at + 6, r.err.find(',', log_at) - log_at - 6);
    EXPECT_TRUE(fs::is_regular_file(log)) << log;
    EXPECT_NE(read_file(log).find("no_such_controller"), std::string::npos) << log;
    EXPECT_EQ(finished_points(base / "out").size(), 1u);
    EXPECT_TRUE(temp_dirs(base / "out").empty());
    EXPECT_EQ(std::distance(fs::directory_iterator(base / "out" / "failed"), fs::directory_iterator{}), 2)
        << "the failed point's run.log and point.cfg";
    const auto again = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", (base / "out").string(), "--progress", "lines"});
    EXPECT_EQ(again.exit_code, 2);
    EXPECT_NE(again.err.find("1 already done, running 1"), std::string::npos) << again.err;
}

// Issue 13 point 8: a point whose settings run cannot read named the point's temporary settings
// file (DIR/points/.tmp-<id>-<host>-<pid>-<n>/point.cfg, gone once the sweep ends). The message now
// names DIR/failed/<id>.cfg, kept beside the log, which reproduces the failure with run --config.
TEST_F(SweepCli, FailedPointNamesItsKeptSettingsNotATemporaryFile) {
    const fs::path base = fresh_dir("sweep-failed-cfg");
    // A second point that runs: a grid none of whose points would run is refused before it starts
    // (AGridNoPointOfWhichWouldRunIsRefusedBeforeAnythingIsWritten).
    write_text(base / "grid.in", "engine = euler\nlead-profile = " L2D_SOURCE_DIR "/data/lead_profiles/synthetic_smooth.csv\n"
                                 "duration = abc, 2\n");
    const auto r = run_cli({"sweep", "--grid", (base / "grid.in").string(), "--out", (base / "out").string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.find(".tmp-"), std::string::npos) << r.err;
    const auto at = r.err.find("--config " + (base / "out" / "failed").string() + "/");
    ASSERT_NE(at, std::string::npos) << r.err;
    const std::string kept = r.err.substr(at + 9, r.err.find(':', at) - at - 9);
    ASSERT_TRUE(fs::is_regular_file(kept)) << kept;
    EXPECT_NE(read_file(kept).find("duration = abc"), std::string::npos);
    const auto rerun = run_cli({"run", "--config", kept, "--out", (base / "rerun").string()});
    EXPECT_EQ(rerun.exit_code, 2);
    EXPECT_NE(rerun.err.find("the argument ('abc') for option 'duration' is invalid"), std::string::npos) << rerun.err;
}

/// The rows of `point` in a results.csv, without the columns before `skip` (its options).
std::vector<std::string> rows_of(const std::string& results, int point, int skip) {
    std::vector<std::string> rows;
    std::istringstream in(results);
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind(std::to_string(point) + ",", 0) != 0) continue;
        std::size_t at = 0;
        for (int k = 0; k < skip; ++k) at = line.find(',', at) + 1;
        rows.push_back(line.substr(at));
    }
    return rows;
}

// The summary.csv rows (without the header) of `run` on Euler behind the smooth synthetic lead for
// 20 s with `args`, into `out`: what a sweep point of these settings must have in results.csv.
std::vector<std::string> direct_run_rows(const fs::path& out, std::vector<std::string> args) {
    std::vector<std::string> cmd{"run", "--engine", "euler", "--lead-profile",
                                 L2D_SOURCE_DIR "/data/lead_profiles/synthetic_smooth.csv", "--duration", "20", "--out", out.string()};
    cmd.insert(cmd.end(), args.begin(), args.end());
    const auto r = run_cli(cmd);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::vector<std::string> rows;
    std::istringstream lines(read_file(out / "summary.csv"));
    for (std::string line; std::getline(lines, line);) rows.push_back(line);
    if (!rows.empty()) rows.erase(rows.begin());  // header
    return rows;
}

// A review's grid over controllers x phi ran every controller that reads no phi once per phi value
// (18 of 48 points repeats). Such points now share the first one's run: linked, not run, in a
// local sweep and in job-array tasks alike, their rows in results.csv a direct run's.
TEST(SweepSharedRuns, PointsDifferingOnlyInAPhiTheirControllerDoesNotReadRunOnce) {
    const fs::path base = fresh_dir("sweep-shared");
    const fs::path grid = base / "grid.in";
    write_text(grid, "engine = euler\nlead-profile = " L2D_SOURCE_DIR "/data/lead_profiles/synthetic_smooth.csv\n"
                     "duration = 20\ncontroller = idm, lstm\nphi = 0, pi/4, pi/2\n");
    const fs::path dir = base / "out";
    const auto r = run_cli({"sweep", "--grid", grid.string(), "--out", dir.string(), "--workers", "2", "--progress", "lines"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("sweep: 4 run, 2 linked, 0 skipped, 0 failed"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("2 point(s) differ from an earlier point only in options their controller does not read (phi, another "
                       "controller's CONTROLLER.NAME parameter)"),
              std::string::npos) << r.err;
    EXPECT_NE(r.err.find("sweep: 6 points, 0 already done, 2 sharing another's run, running 4 with 2 workers"),
              std::string::npos) << r.err;
    const auto list = run_cli({"sweep", "--grid", grid.string(), "--list"});
    std::vector<std::string> ids;
    std::istringstream in(list.out);
    for (std::string index, id, rest; in >> index >> id && std::getline(in, rest);) ids.push_back(id);
    ASSERT_EQ(ids.size(), 6u) << list.out;
    for (int i : {1, 2}) {
        EXPECT_TRUE(fs::is_symlink(dir / "points" / ids[i])) << i;
        EXPECT_EQ(fs::read_symlink(dir / "points" / ids[i]), fs::path(ids[0])) << i;
    }
    for (int i : {0, 3, 4, 5}) EXPECT_FALSE(fs::is_symlink(dir / "points" / ids[i])) << i;
    // Point 1's rows (idm at pi/4) are those of `run --phi pi/4` itself.
    const std::vector<std::string> summary = direct_run_rows(base / "single", {"--controller", "idm", "--phi", "pi/4"});
    const std::string results = read_file(dir / "results.csv");
    EXPECT_EQ(rows_of(results, 1, 8), summary);  // point, point_id, 5 options, outcome
    EXPECT_EQ(rows_of(results, 2, 8), summary);
    EXPECT_NE(rows_of(results, 4, 8), rows_of(results, 3, 8));  // lstm reads phi
    const auto resume = run_cli({"sweep", "--grid", grid.string(), "--out", dir.string()});
    EXPECT_NE(resume.out.find("sweep: 0 run, 6 skipped"), std::string::npos) << resume.out;

    // Job-array tasks, a linked point's first: its link resolves once its run's task has run.
    const fs::path tasks = base / "tasks";
    ASSERT_EQ(run_cli({"sweep", "--grid", grid.string(), "--out", tasks.string(), "--point", "2"}).exit_code, 0);
    EXPECT_TRUE(fs::is_symlink(tasks / "points" / ids[2]));
    const auto early = run_cli({"sweep", "--grid", grid.string(), "--out", tasks.string(), "--merge"});
    EXPECT_EQ(early.exit_code, 1);
    EXPECT_NE(early.out.find("no point finished, " + (tasks / "results.csv").string() + " not written"), std::string::npos)
        << early.out;
    EXPECT_FALSE(fs::exists(tasks / "results.csv"));
    for (int i : {0, 1, 3, 4, 5})
        ASSERT_EQ(run_cli({"sweep", "--grid", grid.string(), "--out", tasks.string(), "--point", std::to_string(i)}).exit_code, 0);
    ASSERT_EQ(run_cli({"sweep", "--grid", grid.string(), "--out", tasks.string(), "--merge"}).exit_code, 0);
    EXPECT_EQ(read_file(tasks / "results.csv"), results);
    // A linked point's task whose shared run fails its check fails (it re-linked to the same run,
    // "re-running it", exit 0: a review of the change).
    test::write_text(tasks / "points" / ids[0] / "summary.csv", read_file(tasks / "points" / ids[0] / "summary.csv") + "x\n");
    const auto broken = run_cli({"sweep", "--grid", grid.string(), "--out", tasks.string(), "--point", "1"});
    EXPECT_EQ(broken.exit_code, 1) << broken.err;
    EXPECT_NE(broken.err.find("point 1 (" + ids[1] + ") shares the run of point 0 (" + ids[0] +
                              "), which fails its check (summary.csv"), std::string::npos) << broken.err;
    const auto merge = run_cli({"sweep", "--grid", grid.string(), "--out", tasks.string(), "--merge"});
    EXPECT_EQ(merge.exit_code, 1);
    EXPECT_NE(merge.err.find("point 1 (" + ids[1] + ") fails its check (summary.csv"), std::string::npos) << merge.err;
    EXPECT_NE(merge.err.find(", the files of point 0 (" + ids[0] + ")'s run, which it shares): not merged"),
              std::string::npos) << merge.err;

    // A point of its own run found as a link (of another learn2drive's sharing) is run.
    fs::remove_all(dir / "points" / ids[3]);
    fs::create_directory_symlink(ids[0], dir / "points" / ids[3]);
    const auto own = run_cli({"sweep", "--grid", grid.string(), "--out", dir.string()});
    EXPECT_NE(own.out.find("sweep: 1 run, 5 skipped"), std::string::npos) << own.out;
    EXPECT_FALSE(fs::is_symlink(dir / "points" / ids[3]));
    EXPECT_EQ(read_file(dir / "results.csv"), results);
}

// A controller-param scoped to another controller reaches no run of this one: a grid over
// controllers with `follower_stopper.r_window_s = 0, 30` ran idm twice, with identical results.
// Such points share a run as the phi points above; a scoped parameter run refuses (a misspelt
// name) is the point's own, which fails as run does.
TEST(SweepSharedRuns, PointsDifferingOnlyInAnotherControllersParameterRunOnce) {
    const fs::path base = fresh_dir("sweep-shared-params");
    const std::string head = "engine = euler\nlead-profile = " L2D_SOURCE_DIR "/data/lead_profiles/synthetic_smooth.csv\n"
                             "duration = 20\n";
    const fs::path grid = base / "grid.in";
    write_text(grid, head + "controller = idm, follower_stopper\n"
                            "controller-param = follower_stopper.r_window_s=0, follower_stopper.r_window_s=30\n");
    const fs::path dir = base / "out";
    const auto r = run_cli({"sweep", "--grid", grid.string(), "--out", dir.string(), "--progress", "lines"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("sweep: 3 run, 1 linked, 0 skipped, 0 failed"), std::string::npos) << r.out;
    const auto list = run_cli({"sweep", "--grid", grid.string(), "--list"});
    std::vector<std::string> ids;
    std::istringstream in(list.out);
    for (std::string index, id, rest; in >> index >> id && std::getline(in, rest);) ids.push_back(id);
    ASSERT_EQ(ids.size(), 4u) << list.out;
    EXPECT_EQ(fs::read_symlink(dir / "points" / ids[1]), fs::path(ids[0]));
    for (int i : {0, 2, 3}) EXPECT_FALSE(fs::is_symlink(dir / "points" / ids[i])) << i;
    const std::vector<std::string> summary =
        direct_run_rows(base / "single", {"--controller", "idm", "--controller-param", "follower_stopper.r_window_s=30"});
    const std::string results = read_file(dir / "results.csv");
    EXPECT_EQ(rows_of(results, 1, 8), summary);  // point, point_id, 5 options, outcome
    EXPECT_NE(rows_of(results, 3, 8), rows_of(results, 2, 8));  // follower_stopper reads it

    const fs::path bad = base / "bad.in";
    write_text(bad, head + "controller = idm\ncontroller-param = follower_stopper.r_window_s=30, follower_stopper.r_windows=30\n");
    const auto refused = run_cli({"sweep", "--grid", bad.string(), "--out", (base / "bad").string(), "--progress", "lines"});
    EXPECT_EQ(refused.exit_code, 2) << refused.err;
    EXPECT_NE(refused.out.find("sweep: 1 run, 0 skipped, 1 failed"), std::string::npos) << refused.out;
    EXPECT_NE(refused.err.find("controller 'follower_stopper' has no parameter 'r_windows'"), std::string::npos) << refused.err;
    // An unknown controller reads every parameter (as every phi): each point runs and fails with
    // run's message, none is linked to the other's failed run (a review of the change).
    const fs::path unknown = base / "unknown.in";
    write_text(unknown, head + "controller = nosuch, idm\ncontroller-param = follower_stopper.r_window_s=0, follower_stopper.r_window_s=30\n");
    const auto both = run_cli({"sweep", "--grid", unknown.string(), "--out", (base / "unknown").string(), "--progress", "lines"});
    EXPECT_EQ(both.exit_code, 2) << both.err;
    EXPECT_NE(both.out.find("sweep: 1 run, 1 linked, 0 skipped, 2 failed"), std::string::npos) << both.out << both.err;
    EXPECT_EQ(both.err.find("shares the run of"), std::string::npos) << both.err;
}

// A phi run refuses is a point of its own, which fails as run does: `phi = 0, 3` linked the phi = 3
// point to the phi = 0 run and merged it, exit 0; `phi = bogus, 0` failed the valid point as sharing
// the refused one's run (a review of the change).
TEST(SweepSharedRuns, APhiRunRefusesIsNotShared) {
    const fs::path base = fresh_dir("sweep-shared-bad-phi");
    for (const auto& [phis, failed] : std::vector<std::pair<std::string, std::string>>{{"0, 3", "1"}, {"bogus, 0", "0"}}) {
        const fs::path grid = base / "grid.in";
        write_text(grid, "engine = euler\nlead-profile = " L2D_SOURCE_DIR "/data/lead_profiles/synthetic_smooth.csv\n"
                         "duration = 10\ncontroller = idm\nphi = " + phis + "\n");
        const fs::path dir = base / ("out-" + failed);
        const auto r = run_cli({"sweep", "--grid", grid.string(), "--out", dir.string(), "--progress", "lines"});
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.out.find("sweep: 1 run, 0 skipped, 1 failed"), std::string::npos) << r.out;
        EXPECT_NE(r.err.find("learn2drive sweep: point " + failed + " ("), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("learn2drive run: --phi: "), std::string::npos) << r.err;
        EXPECT_NE(r.out.find("merged 1 of 2 points"), std::string::npos) << r.out;
    }
}

/// One malformed grid file per kind: exit 2 and one line "learn2drive sweep: FILE:LINE: problem".
TEST(SweepCliErrors, MalformedGridFilesExitTwoWithOneLine) {
    const fs::path base = fresh_dir("sweep-bad-grids");
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"", ": no options set"},
        {"phi 0\n", ":1: expected 'name = value"},
        {"phi = 0,\n", ":1: empty value"},
        {"seed = 1\nseed = 2\n", ":2: 'seed' is set twice"},
        {"seed = 1, 1\n", ":1: value '1' of 'seed' is listed twice"},
        {"av = \"2,6\n", ":1: unterminated quote"},
        {"phi = 0:pi/2\n", ":1: range '0:pi/2' must be start:stop:count"},
        {"phi = 0:pi/2:1\n", ":1: range '0:pi/2:1': count must be an integer >= 2"},
        {"phi = zero:pi/2:3\n", "start and stop must be numbers or multiples of pi"},
        {"seed = 3..1\n", ":1: range '3..1' is empty"},
        {"phy = 0.1\n", ":1: 'phy' is not an option of learn2drive run"},
        {"out = /tmp/x\n", ":1: 'out' cannot be set in a grid"},
    };
    int n = 0;
    for (const auto& [text, message] : cases) {
        const fs::path grid = base / ("bad" + std::to_string(n++) + ".grid");
        write_text(grid, text);
        const auto r = run_cli({"sweep", "--grid", grid.string(), "--out", (base / "out").string()});
        EXPECT_EQ(r.exit_code, 2) << text;
        EXPECT_EQ(r.err.rfind("learn2drive sweep: " + grid.string(), 0), 0u) << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << "grid:\n" << text << "stderr: " << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
    const auto missing = run_cli({"sweep", "--grid", (base / "nope.grid").string(), "--out", (base / "out").string()});
    EXPECT_EQ(missing.exit_code, 2);
    EXPECT_NE(missing.err.find("nope.grid: cannot open grid file: No such file or directory"), std::string::npos) << missing.err;
    EXPECT_FALSE(fs::exists(base / "out")) << "nothing is written for a bad grid";
    const auto bad_emit = run_cli({"sweep", "--grid", (base / "bad1.grid").string(), "--out", "x", "--emit", "pbs"});
    EXPECT_EQ(bad_emit.exit_code, 2);
    // Options that were ignored (a break-it review): --workers of a task, --list beside --emit.
    write_text(base / "good.grid", "engine = euler\nduration = 2\nseed = 1, 2\n");
    for (const auto& [extra, says] : std::vector<std::pair<std::vector<std::string>, std::string>>{
             {{"--point", "0", "--workers", "7"}, "--workers: not with --point"},
             {{"--emit", "slurm", "--list"}, "--point, --merge, --emit and --list exclude each other"}}) {
        std::vector<std::string> args{"sweep", "--grid", (base / "good.grid").string(), "--out", (base / "out").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(base / "out"));
}

// Issue 13 F6: a FIFO as --grid blocked forever; a range over all of int64 overflowed the length
// check and grew to 4.3 GB. Both exit 2 at once with one line now.
TEST(SweepCliErrors, FifoGridAndOverflowingRangeExitTwoAtOnce) {
    const fs::path base = fresh_dir("sweep-fifo-grid");
    fs::create_directories(base);
    const fs::path fifo = base / "grid.fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = run_cli({"sweep", "--grid", fifo.string(), "--out", (base / "out").string()});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "learn2drive sweep: " + fifo.string() + ": is a FIFO, not a regular file (grid file)\n");
    write_text(base / "huge.grid", "seed = -9223372036854775808..9223372036854775807\n");
    const auto huge = run_cli({"sweep", "--grid", (base / "huge.grid").string(), "--out", (base / "out").string()});
    EXPECT_EQ(huge.exit_code, 2);
    EXPECT_NE(huge.err.find("huge.grid:1: range '-9223372036854775808..9223372036854775807' makes more than 1000000 values"),
              std::string::npos)
        << huge.err;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 30.0);
    EXPECT_FALSE(fs::exists(base / "out"));
}

// Issue 13 F15: a sweep refused by DIR's lock had already overwritten DIR/grid.txt. Now it
// changes nothing in DIR.
TEST(SweepCliErrors, SweepRefusedByTheLockChangesNothingInDir) {
    const fs::path base = fresh_dir("sweep-locked");
    const fs::path dir = base / "out";
    fs::create_directories(dir / "points");  // a running sweep makes points/ before it writes grid.txt
    write_text(dir / "grid.txt", "# the running sweep's grid\nseed = 1\n");
    const int fd = ::open((dir / ".sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // this test plays the running sweep
    auto before = l2d::test::files_in(dir);
    std::sort(before.begin(), before.end());
    write_text(base / "other.grid", small_grid(2, 1, 5));
    const auto r = run_cli({"sweep", "--grid", (base / "other.grid").string(), "--out", dir.string()});
    ::close(fd);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("is in use by another learn2drive sweep"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(read_file(dir / "grid.txt"), "# the running sweep's grid\nseed = 1\n");
    auto after = l2d::test::files_in(dir);
    std::sort(after.begin(), after.end());
    EXPECT_EQ(after, before);
}

// --list printed a grid value's control bytes raw (a break-it review: a NUL; an ESC would drive the
// terminal), where error messages escape them: escaped the same way (printable_message).
TEST(SweepList, ControlBytesInAGridValueAreEscaped) {
    const fs::path dir = fresh_dir("sweep-list-escape");
    write_text(dir / "grid.txt", "engine = euler\ncontroller = \"a\x1b[31mb\"\n");
    const auto list = run_cli({"sweep", "--grid", (dir / "grid.txt").string(), "--list"});
    ASSERT_EQ(list.exit_code, 0) << list.err;
    EXPECT_NE(list.out.find("controller=a\\x1b[31mb"), std::string::npos) << list.out;
    EXPECT_EQ(list.out.find('\x1b'), std::string::npos) << list.out;
}

}  // namespace
}  // namespace l2d::sweep_test
