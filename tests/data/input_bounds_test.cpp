// Issue 13, bounded inputs and clean interrupts of the data commands (points 2 and 4; findings F5,
// F6, F13 and "data lead-profile can write profiles that run rejects"), each with the exact case
// of the issue:
//   - FIFOs, /dev/zero and directories as input files are refused at once (exit 2, one line), for
//     every reader of user files outside `run`'s own option parsing: lead profiles (also through
//     `run --lead-profile` and `--replay`), trajectory files, models, IDM parameter files;
//   - implausible values (1e308 m/s speeds and gaps, times a year apart) are refused by the loaders;
//   - `calibrate --threads 100000`, `calibrate --dt 1e-9` and `data lead-profile --dt 1e-9` exit 2
//     with one line instead of aborting or growing without bound;
//   - `calibrate` ends cleanly on SIGINT, SIGTERM and SIGHUP: exit 128 + signal, nothing written.
#include "bridge/lead_profile.h"
#include "bridge/scenario.h"
#include "common/input_file.h"
#include "controller/lstm_model.h"
#include "tests/data/test_files.h"
#include "tools/data/ared_loader.h"
#include "tools/data/circles_loader.h"
#include "tools/data/data_error.h"
#include "tools/data/load_dataset.h"
#include "tools/data/resample.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {
namespace fs = std::filesystem;
using l2d::data::test::openacc_file;
using l2d::data::test::write_temp;

struct Outcome {
    int exit_code;
    std::vector<std::string> stderr_lines;
};

/// Runs learn2drive through the shell under `timeout 30` (exit 124 means it hung).
Outcome run_cli(const std::string& args) {
    const std::string err = write_temp("bounds_stderr.txt", "");
    const std::string cmd = std::string("timeout 30 '") + L2D_CLI + "' " + args + " >/dev/null 2>'" + err + "' </dev/null";
    const int status = std::system(cmd.c_str());
    Outcome o{WIFEXITED(status) ? WEXITSTATUS(status) : -1, {}};
    std::ifstream e(err);
    for (std::string line; std::getline(e, line);) o.stderr_lines.push_back(line);
    return o;
}

std::string first_line(const Outcome& o) { return o.stderr_lines.empty() ? "" : o.stderr_lines[0]; }

/// A FIFO nobody writes to: opening it for reading blocks forever unless the reader takes care.
std::string make_fifo(const std::string& name) {
    const std::string path = write_temp(name, "");
    fs::remove(path);
    EXPECT_EQ(::mkfifo(path.c_str(), 0644), 0);
    return path;
}

std::string message_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const l2d::InputError& e) {
        return e.what();
    }
    return "(no error)";
}

// --- F6: non-regular and oversized input files ----------------------------------------------

TEST(InputBounds, ReadersRefuseFifosDevZeroAndDirectoriesAtOnce) {
    const std::string fifo = make_fifo("in.fifo");
    const std::string dir = fs::path(write_temp("dir-marker", "")).parent_path().string();
    struct Reader {
        const char* name;
        std::function<void(const std::string&)> read;
    };
    const std::vector<Reader> readers = {
        {"lead profile", [](const std::string& p) { l2d::LeadProfile::load(p); }},
        {"trajectory (auto)", [](const std::string& p) { l2d::data::load_dataset(p); }},
        {"openacc", [](const std::string& p) { l2d::data::load_dataset(p, "openacc"); }},
        {"ared", [](const std::string& p) { l2d::data::load_dataset(p, "ared"); }},
        {"circles", [](const std::string& p) { l2d::data::load_dataset(p, "circles"); }},
        {"model", [](const std::string& p) { l2d::LstmNetwork::load(p); }},
        {"idm params", [](const std::string& p) {
             l2d::ScenarioOptions o;
             l2d::load_idm_params_file(p, o);
         }},
    };
    for (const auto& r : readers) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string m = message_of([&] { r.read(fifo); });
        EXPECT_NE(m.find(fifo), std::string::npos) << r.name << ": " << m;
        EXPECT_NE(m.find("is a FIFO, not a regular file"), std::string::npos) << r.name << ": " << m;
        EXPECT_NE(message_of([&] { r.read("/dev/zero"); }).find("is a character device, not a regular file"), std::string::npos)
            << r.name << ": " << message_of([&] { r.read("/dev/zero"); });
        EXPECT_NE(message_of([&] { r.read(dir); }).find("is a directory, not a regular file"), std::string::npos)
            << r.name << ": " << message_of([&] { r.read(dir); });
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0) << r.name;
    }
}

// A break-it review: an OpenACC file saved with a UTF-8 byte order mark was "unknown layout" (the
// lead-profile reader and the grid parser drop the mark). The loaders drop it too now.
TEST(InputBounds, ATrajectoryFileWithAByteOrderMarkLoads) {
    const std::string original = openacc_file("part22");
    std::ifstream in(original, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string bom = write_temp("bom_openacc.csv", "\xEF\xBB\xBF" + text);
    for (const char* format : {"auto", "openacc"}) {
        const l2d::data::Dataset with = l2d::data::load_dataset(bom, format);
        const l2d::data::Dataset without = l2d::data::load_dataset(original, format);
        EXPECT_EQ(with.format, "openacc") << format;
        EXPECT_EQ(with.data_rows, without.data_rows) << format;
        EXPECT_EQ(with.vehicles.size(), without.vehicles.size()) << format;
    }
}

TEST(InputBounds, FilesAboveTheirSizeCapAreRefusedBeforeReading) {
    // Sparse files: the size is what counts, no disk is used.
    const std::string big = write_temp("big.csv", "t_s,speed_mps\n0,1\n1,1\n");
    ASSERT_EQ(::truncate(big.c_str(), static_cast<off_t>(l2d::kMaxSmallCsvBytes + 1)), 0);
    EXPECT_NE(message_of([&] { l2d::LeadProfile::load(big); }).find("above the limit of 67108864 bytes"), std::string::npos)
        << message_of([&] { l2d::LeadProfile::load(big); });
    const std::string model = write_temp("big.l2dm", "L2DM 3\n");
    ASSERT_EQ(::truncate(model.c_str(), static_cast<off_t>(l2d::kMaxModelFileBytes + 1)), 0);
    EXPECT_NE(message_of([&] { l2d::LstmNetwork::load(model); }).find("above the limit of 16777216 bytes"), std::string::npos)
        << message_of([&] { l2d::LstmNetwork::load(model); });
    const std::string trajectory = write_temp("big_traj.csv", "Date,1\n");
    ASSERT_EQ(::truncate(trajectory.c_str(), static_cast<off_t>(l2d::kMaxTrajectoryFileBytes + 1)), 0);
    EXPECT_NE(message_of([&] { l2d::data::load_dataset(trajectory); }).find("above the limit of 1073741824 bytes"), std::string::npos)
        << message_of([&] { l2d::data::load_dataset(trajectory); });
}

/// The exact command-line cases: each exits 2 at once with one line naming the file.
TEST(InputBounds, CommandsGivenAFifoOrDevZeroExitTwoWithOneLine) {
    const std::string fifo = make_fifo("cli.fifo");
    const std::string out = write_temp("cli-out-marker", "");
    const std::string out_dir = fs::path(out).parent_path().string() + "/never-run";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"run --engine euler --duration 1 --lead-profile '" + fifo + "' --out '" + out_dir + "'", fifo + ": is a FIFO"},
        {"run --engine euler --duration 1 --lead-profile /dev/zero --out '" + out_dir + "'", "/dev/zero: is a character device"},
        {"run --engine euler --duration 1 --replay '2=" + fifo + "' --out '" + out_dir + "'", fifo + ": is a FIFO"},
        {"run --engine euler --duration 1 --controller lstm --model /dev/zero --out '" + out_dir + "'", "/dev/zero"},
        {"run --engine euler --duration 1 --idm-params '" + fifo + "' --out '" + out_dir + "'", fifo + ": is a FIFO"},
        {"data lead-profile --file '" + fifo + "' --out '" + out_dir + ".csv'", fifo + ": is a FIFO"},
        {"data consistency --file /dev/zero", "/dev/zero: is a character device"},
        {"calibrate --file '" + fifo + "' --out '" + out_dir + ".csv'", fifo + ": is a FIFO"},
    };
    for (const auto& [args, message] : cases) {
        const Outcome o = run_cli(args);
        EXPECT_EQ(o.exit_code, 2) << args << "\n" << first_line(o);
        ASSERT_EQ(o.stderr_lines.size(), 1u) << args;
        EXPECT_NE(o.stderr_lines[0].find(message), std::string::npos) << args << "\n" << o.stderr_lines[0];
    }
    EXPECT_FALSE(fs::exists(out_dir));
    EXPECT_FALSE(fs::exists(out_dir + ".csv"));
}

// --- F13: plausibility bounds of the loaders --------------------------------------------------

const char* kMeta = "Date,9,10,2019\nVehicle_order,A,B\nNumber_of_vehicles,2\nACC,0\nDistance_setting,\n";

TEST(InputBounds, LoadersRefuse1e308SpeedsAndGaps) {
    const std::string ok_rows = "0,5,5,10\n0.1,5,5,10\n0.2,5,5,10\n";
    auto openacc = [&](const std::string& bad_row) {
        return write_temp("bounds_openacc.csv", std::string(kMeta) + "Time,Speed1,Speed2,IVS1\n" + ok_rows + bad_row);
    };
    EXPECT_NE(message_of([&] { l2d::data::load_dataset(openacc("0.3,1e308,5,10\n")); })
                  .find(":10: column 'Speed1': 1e308 m/s is outside the plausible range [0, 100] m/s"),
              std::string::npos)
        << message_of([&] { l2d::data::load_dataset(openacc("0.3,1e308,5,10\n")); });
    EXPECT_NE(message_of([&] { l2d::data::load_dataset(openacc("0.3,5,5,1e308\n")); })
                  .find(":10: column 'IVS1': 1e308 m is outside the plausible range [-10, 1000] m"),
              std::string::npos);
    const std::string ared_header = "veh_id,timestamp,cam_velocity,leader_id,cam_leader_gap\n";
    const std::string ared_ok = "1,0,5,2,10\n1,0.1,5,2,10\n";
    EXPECT_NE(message_of([&] { l2d::data::load_ared(write_temp("b_ared1.csv", ared_header + ared_ok + "1,0.2,1e308,2,10\n")); })
                  .find(":4: column 'cam_velocity': 1e308 m/s is outside the plausible range"),
              std::string::npos);
    EXPECT_NE(message_of([&] { l2d::data::load_ared(write_temp("b_ared2.csv", ared_header + ared_ok + "1,0.2,5,2,1e308\n")); })
                  .find(":4: column 'cam_leader_gap': 1e308 m is outside the plausible range"),
              std::string::npos);
    const std::string circles_header = "Time,Velocity,SpaceGap,RelativeVelocity\n";
    const std::string circles_ok = "0,36,20,0\n0.1,36,20,0\n";
    EXPECT_NE(message_of([&] { l2d::data::load_circles(write_temp("b_c1.csv", circles_header + circles_ok + "0.2,1e308,20,0\n")); })
                  .find(":4: column 'Velocity': 1e308 km/h is above the plausible maximum of 360 km/h"),
              std::string::npos);
    EXPECT_NE(message_of([&] { l2d::data::load_circles(write_temp("b_c2.csv", circles_header + circles_ok + "0.2,36,1e308,0\n")); })
                  .find(":4: column 'SpaceGap': 1e308 m is above the plausible maximum of 1000 m"),
              std::string::npos);
    // The lead profile of `run`: speed 1e300 m/s.
    const std::string lead = write_temp("b_lead.csv", "t_s,speed_mps\n0,10\n1,1e300\n");
    EXPECT_NE(message_of([&] { l2d::LeadProfile::load(lead); }).find(":3: speed 1e+300 m/s is above the plausible maximum of 100 m/s"),
              std::string::npos)
        << message_of([&] { l2d::LeadProfile::load(lead); });
}

TEST(InputBounds, TimesSpreadImplausiblyAreRefusedNotAllocated) {
    // Three rows 1/10 s apart and one 31 years later: the sampling grid would have 1e10 points.
    const std::string ared = write_temp("b_spread.csv", "veh_id,timestamp,cam_velocity,leader_id,cam_leader_gap\n"
                                                        "1,0,5,2,10\n1,0.1,5,2,10\n1,0.2,5,2,10\n1,1e9,5,2,10\n");
    EXPECT_NE(message_of([&] { l2d::data::load_ared(ared); }).find("times implausibly spread"), std::string::npos)
        << message_of([&] { l2d::data::load_ared(ared); });
    const std::string circles = write_temp("b_spread_c.csv", "Time,Velocity,SpaceGap,RelativeVelocity\n"
                                                             "0,36,20,0\n0.1,36,20,0\n0.2,36,20,0\n1e9,36,20,0\n");
    EXPECT_NE(message_of([&] { l2d::data::load_circles(circles); }).find("times implausibly spread"), std::string::npos);
}

TEST(InputBounds, ResamplingIsCappedInStepAndSamples) {
    const l2d::data::Dataset d = l2d::data::load_dataset(openacc_file("part22"));
    EXPECT_NE(message_of([&] { l2d::data::resample(d, 1e-9); }).find("outside [0.001"), std::string::npos)
        << message_of([&] { l2d::data::resample(d, 1e-9); });
    // A legal step on a long segment: the sample count is checked before anything is allocated.
    l2d::data::TrajectorySegment seg;
    seg.dt_s = 0.1;
    seg.time_s = {0.0, 1e5};
    seg.speed_mps = {1.0, 1.0};
    seg.gap_m = {10.0, 10.0};
    EXPECT_NE(message_of([&] { l2d::data::resample(seg, 1e-3); }).find("more than the limit of 20000000"), std::string::npos)
        << message_of([&] { l2d::data::resample(seg, 1e-3); });
}

// --- F5, F6 (derived sizes), lead profiles that run rejects ------------------------------------

TEST(InputBounds, CalibrateThreadsAndStepsAreBounded) {
    const std::string out = write_temp("never_params.csv", "");
    fs::remove(out);
    const std::string file = "--file '" + openacc_file("part22") + "' --out '" + out + "'";
    Outcome o = run_cli("calibrate --threads 100000 " + file);
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--threads must be in [1, 1024] (got 100000)"), std::string::npos) << o.stderr_lines[0];
    o = run_cli("calibrate --dt 1e-9 " + file);
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--dt must be in [0.001, 10] s (got 1e-09)"), std::string::npos) << o.stderr_lines[0];
    o = run_cli("calibrate --grid-points 1000 " + file);
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    EXPECT_EQ(o.stderr_lines.size(), 1u);
    // The search bound on v0 and the Nelder-Mead starts (both ran, unbounded, before).
    o = run_cli("calibrate --v0-max 1e300 " + file);
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--v0-max must be at most 70 m/s (got 1e+300)"), std::string::npos) << o.stderr_lines[0];
    o = run_cli("calibrate --refine-starts 100000000 " + file);
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--refine-starts must be in [1, 1000] (got 100000000)"), std::string::npos) << o.stderr_lines[0];
    // A break-it review: 0 ran one start anyway, its table saying "from the best 0 grid points";
    // a --holdout-file that is also a --file reported the fit as its held-out error.
    o = run_cli("calibrate --refine-starts 0 " + file);
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--refine-starts must be in [1, 1000] (got 0)"), std::string::npos) << o.stderr_lines[0];
    o = run_cli("calibrate --holdout-file '" + openacc_file("part22") + "' " + file);
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--holdout-file " + openacc_file("part22") + ": is also a --file"), std::string::npos)
        << o.stderr_lines[0];
    EXPECT_FALSE(fs::exists(out));
}

TEST(InputBounds, LeadProfileStepIsBoundedAndRejectedProfilesAreNotWritten) {
    const std::string out = write_temp("never_lead.csv", "");
    fs::remove(out);
    const std::string file = "data lead-profile --file '" + openacc_file("part22") + "' --vehicle 2 --out '" + out + "'";
    Outcome o = run_cli(file + " --dt 1e-9");
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--dt must be in [0.001, 10] s (got 1e-09)"), std::string::npos) << o.stderr_lines[0];
    // Below 1 ms the 4-decimal times would repeat (run: "time t_s is not increasing").
    o = run_cli(file + " --dt 0.00004");
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    // A window shorter than one step made a one-sample profile, which run rejects.
    o = run_cli(file + " --t0 5400 --t1 5400.05");
    EXPECT_EQ(o.exit_code, 2) << first_line(o);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("not written, run --lead-profile would reject it: " + out + ": needs at least two samples"),
              std::string::npos)
        << o.stderr_lines[0];
    EXPECT_FALSE(fs::exists(out));
    EXPECT_FALSE(fs::exists(out + ".provenance.md"));
    // A normal window is written and loads as run loads it.
    o = run_cli(file + " --t0 5400 --t1 5410 --dt 0.001");
    ASSERT_EQ(o.exit_code, 0) << first_line(o);
    EXPECT_NEAR(l2d::LeadProfile::load(out).duration_s(), 10.0, 1e-9);
}

// --- Point 4: calibrate ends cleanly on SIGINT, SIGTERM, SIGHUP -------------------------------

class CalibrateSignal : public ::testing::TestWithParam<int> {};

TEST_P(CalibrateSignal, EndsWithExitCode128PlusSignalAndWritesNothing) {
    const int sig = GetParam();
    const fs::path dir = fs::path(write_temp("sig-marker", "")).parent_path() / ("calibrate-" + std::to_string(sig));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string out = (dir / "params.csv").string(), err = (dir / "stderr.txt").string();
    // 12 grid points per parameter (3 million sets): minutes of work, so the signal lands mid-way.
    const std::vector<std::string> args = {L2D_CLI, "calibrate", "--file", openacc_file("part22"), "--grid-points", "12",
                                           "--threads", "2", "--out", out};
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(fd, 2);
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        std::vector<char*> argv;
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // loaded, into the grid search
    const auto sent = std::chrono::steady_clock::now();
    ASSERT_EQ(::kill(pid, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << " instead of ending cleanly";
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_LT(seconds, 10.0);
    std::ifstream e(err);
    std::vector<std::string> lines;
    for (std::string line; std::getline(e, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 1u);
    EXPECT_NE(lines[0].find("learn2drive calibrate: interrupted by SIG"), std::string::npos) << lines[0];
    // Nothing written, no temporary left.
    for (const auto& entry : fs::directory_iterator(dir)) EXPECT_EQ(entry.path().filename(), "stderr.txt");
}

INSTANTIATE_TEST_SUITE_P(Signals, CalibrateSignal, ::testing::Values(SIGINT, SIGTERM, SIGHUP), [](const auto& p) {
    return p.param == SIGINT ? "SIGINT" : p.param == SIGTERM ? "SIGTERM" : "SIGHUP";
});

}  // namespace
