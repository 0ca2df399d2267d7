// learn2drive platoon-benchmark on a small case: one 60 s drive cut from the shipped part 22 lead
// profile, platoons of 5 and 50 vehicles (AVs at 2, and at 2 and 27), the human-IDM AV and the
// LSTM at phi = pi/2, 2 workers. Checks the tables, the time-space PNGs, that a rerun resumes
// without running anything again, that the per-run metrics agree with the run's summary.csv, and
// the bad-input behaviour (exit 2, one line, nothing written).
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

namespace l2d {
namespace {
namespace fs = std::filesystem;
using test::fresh_dir;
using test::read_file;
using test::run_cli;

using test::have_matplotlib;

/// The first `seconds` (10 seconds + 1 samples at 10 Hz) of the shipped part 22 lead profile.
fs::path short_drive(const fs::path& dir, int seconds = 60) {
    std::ifstream in(L2D_SOURCE_DIR "/data/lead_profiles/openacc_part22_lead.csv");
    std::string text, line;
    for (int k = 0; k < 10 * seconds + 2 && std::getline(in, line); ++k) text += line + "\n";
    const fs::path p = dir / ("drive" + std::to_string(seconds) + ".csv");
    test::write_text(p, text);
    return p;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

std::map<fs::path, fs::file_time_type> point_mtimes(const fs::path& dir) {
    std::map<fs::path, fs::file_time_type> out;
    for (const auto& e : fs::directory_iterator(dir / "points")) out[e.path()] = fs::last_write_time(e.path() / "platoon_metrics.csv");
    return out;
}

TEST(PlatoonBenchmark, SmallRunWritesTablesAndResumes) {
    const fs::path dir = fresh_dir("platoon-benchmark");
    const fs::path drive = short_drive(dir);
    const fs::path out = dir / "out";
    const std::vector<std::string> args{"platoon-benchmark", "--out", out.string(), "--lead-profiles", drive.string(),
                                        "--sizes", "5,50", "--controllers", "idm,lstm@pi/2", "--workers", "2",
                                        "--progress", "lines"};
    const auto r = run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    // 1 drive x 2 sizes x 2 controllers, plus the LSTM without filter in the 5-vehicle platoon.
    EXPECT_NE(r.err.find("sweep: 5 points, 0 already done, running 5 with 2 workers"), std::string::npos) << r.err;
    const auto rows = lines_of(read_file(out / "platoon_benchmark.csv"));
    ASSERT_EQ(rows.size(), 6u) << read_file(out / "platoon_benchmark.csv");
    EXPECT_EQ(rows[0].rfind("drive,vehicles,av_positions,controller,registry_name,phi,safety_filter,point_id,outcome,"
                            "total_fuel_g,mean_speed_mps,followers,followers_speed_std_mps,followers_oscillation_mps,avs,",
                            0),
              0u)
        << rows[0];
    int lstm_off = 0, fifty = 0;
    for (std::size_t k = 1; k < rows.size(); ++k) {
        lstm_off += rows[k].find(",LSTM phi=pi/2,lstm,pi/2,off,") != std::string::npos;
        fifty += rows[k].rfind("drive60,50,\"2,27\",", 0) == 0;
    }
    EXPECT_EQ(lstm_off, 1);
    EXPECT_EQ(fifty, 2) << "the 50-vehicle platoon has AVs at 2 and 27";

    const std::string md = read_file(out / "platoon_benchmark.md");
    for (const char* s : {"## 5 vehicles (AVs at 2)", "## 50 vehicles (AVs at 2,27)", "| human IDM | off |",
                          "| LSTM phi=pi/2 | on |", "| LSTM phi=pi/2 | off |",
                          "### Collisions with and without the safety filter (5 vehicles",
                          "| total fuel (g) | / human |", "| AV lagging share |"})
        EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
    EXPECT_EQ(r.out, md) << "the tables are printed";
    const auto medians = lines_of(read_file(out / "platoon_benchmark_medians.csv"));
    EXPECT_EQ(medians.size(), 1u + 5u);  // 5: idm, lstm | 5: lstm off | 50: idm, lstm

    if (have_matplotlib()) {
        std::string pngs;
        for (const char* name : {"drive60_50veh_human_IDM.png", "drive60_50veh_LSTM_phi_pi_2.png"}) {
            const fs::path p = out / "timespace" / name;
            EXPECT_TRUE(fs::exists(p)) << p;
            pngs += " '" + p.string() + "'";
        }
        const std::string check = "/usr/bin/python3 '" L2D_SOURCE_DIR "/tools/plot/l2d_plot.py' check --min-kb 10" + pngs +
                                  " > '" + (dir / "check.log").string() + "' 2>&1";
        EXPECT_EQ(std::system(check.c_str()), 0) << read_file(dir / "check.log");
    }

    // The rerun finds every point finished: nothing runs, no point file is rewritten, same tables.
    const auto before = point_mtimes(out);
    ASSERT_EQ(before.size(), 5u);
    const auto again = run_cli([&] {
        auto a = args;
        a.push_back("--no-plots");
        return a;
    }());
    ASSERT_EQ(again.exit_code, 0) << again.err;
    EXPECT_NE(again.err.find("sweep: 5 points, 5 already done, running 0"), std::string::npos) << again.err;
    EXPECT_EQ(point_mtimes(out), before);
    EXPECT_EQ(lines_of(read_file(out / "platoon_benchmark.csv")), rows);
}

std::map<std::string, std::string> csv_row(const fs::path& path, std::size_t row) {
    const auto lines = lines_of(read_file(path));
    std::map<std::string, std::string> out;
    std::vector<std::string> head, cells;
    std::istringstream h(lines.at(0)), c(lines.at(row));
    for (std::string x; std::getline(h, x, ',');) head.push_back(x);
    for (std::string x; std::getline(c, x, ',');) cells.push_back(x);
    cells.resize(head.size());
    for (std::size_t k = 0; k < head.size(); ++k) out[head[k]] = cells[k];
    return out;
}

// A break-it review: a rerun with other controllers reported "2 time-space diagrams" beside 7 in
// timespace/, 5 of them of controllers and a drive no longer in the tables. The diagrams of the
// earlier tables go when the tables are rewritten (with --no-plots too); a file of the user's stays.
TEST(PlatoonBenchmark, ARerunKeepsOnlyTheDiagramsOfItsOwnTables) {
    if (!have_matplotlib()) GTEST_SKIP() << "python3-matplotlib is not installed";
    const fs::path dir = fresh_dir("platoon-benchmark-rerun");
    const fs::path out = dir / "out";
    const std::string drive = short_drive(dir, 20).string();
    const auto run = [&](const std::string& controllers, bool plots) {
        std::vector<std::string> args{"platoon-benchmark", "--out", out.string(), "--lead-profiles", drive,
                                      "--sizes", "5,30", "--controllers", controllers, "--workers", "2"};
        if (!plots) args.push_back("--no-plots");
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
    };
    const auto diagrams = [&] {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(out / "timespace")) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    };
    run("idm,follower_stopper", true);
    EXPECT_EQ(diagrams(), (std::vector<std::string>{".figures", "drive20_30veh_FollowerStopper.png", "drive20_30veh_human_IDM.png"}));
    test::write_text(out / "timespace" / "notes.txt", "mine\n");
    run("idm,pi_saturation", true);
    EXPECT_EQ(diagrams(), (std::vector<std::string>{".figures", "drive20_30veh_PI_with_saturation.png",
                                                    "drive20_30veh_human_IDM.png", "notes.txt"}));
    // A plotter that fails: the earlier diagrams go with the tables, its log stays in timespace/
    // until a drawing succeeds (a review of the change: it stayed beside good diagrams).
    test::write_text(dir / "fail.py", "import sys\nprint('Error: a plotter that fails', file=sys.stderr)\nsys.exit(1)\n");
    ::setenv("L2D_PLOT_SCRIPT", (dir / "fail.py").c_str(), 1);
    {
        const auto r = run_cli({"platoon-benchmark", "--out", out.string(), "--lead-profiles", drive, "--sizes", "5,30",
                                "--controllers", "idm,pi_saturation", "--workers", "2"});
        EXPECT_EQ(r.exit_code, 1) << r.err;
        EXPECT_NE(r.err.find("plotting failed: Error: a plotter that fails"), std::string::npos) << r.err;
    }
    ::unsetenv("L2D_PLOT_SCRIPT");
    EXPECT_EQ(diagrams(), (std::vector<std::string>{"notes.txt", "plot.log"}));
    run("idm,pi_saturation", true);
    EXPECT_EQ(diagrams(), (std::vector<std::string>{".figures", "drive20_30veh_PI_with_saturation.png",
                                                    "drive20_30veh_human_IDM.png", "notes.txt"}));
    run("idm", false);
    EXPECT_EQ(diagrams(), (std::vector<std::string>{"notes.txt"}));
    for (const auto& e : fs::directory_iterator(out)) EXPECT_EQ(e.path().filename().string().find(".timespace.staging"), std::string::npos);
}

// run --platoon-metrics against the same run's summary.csv (v1 lead, v2 AV, v3-v5 followers).
TEST(PlatoonBenchmark, RunMetricsAgreeWithTheSummary) {
    const fs::path dir = fresh_dir("platoon-metrics-run");
    const auto r = run_cli({"run", "--lead-profile", short_drive(dir).string(), "--controller", "linear_acc",
                            "--platoon-metrics", "--no-timeseries", "--timespace-every", "2", "--out", (dir / "o").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(dir / "o" / "timeseries.csv"));
    const auto ts = lines_of(read_file(dir / "o" / "timespace.csv"));
    EXPECT_EQ(ts.at(0), "t_s,vehicle,position_m,speed_mps");
    EXPECT_EQ(ts.size(), 1u + 5u * 30u) << "5 vehicles at t = 0, 2, ..., 58 s (the last tick is just before 60 s)";
    const auto m = csv_row(dir / "o" / "platoon_metrics.csv", 1);
    double fuel = 0, mean = 0, std_followers = 0;
    std::map<std::string, std::string> av;
    for (std::size_t k = 1; k <= 5; ++k) {
        const auto s = csv_row(dir / "o" / "summary.csv", k);
        fuel += std::stod(s.at("total_fuel_g"));
        mean += std::stod(s.at("mean_speed_mps")) / 5.0;
        if (k >= 3) std_followers += std::stod(s.at("speed_std_mps")) / 3.0;
        if (k == 2) av = s;
    }
    EXPECT_NEAR(std::stod(m.at("total_fuel_g")), fuel, 1e-6 * fuel);
    EXPECT_NEAR(std::stod(m.at("mean_speed_mps")), mean, 1e-9);
    EXPECT_EQ(m.at("followers"), "3");
    EXPECT_NEAR(std::stod(m.at("followers_speed_std_mps")), std_followers, 1e-9);
    EXPECT_NEAR(std::stod(m.at("av_energy_m2ps4")), std::stod(av.at("energy_indicator_m2ps4")), 1e-12);
    EXPECT_NEAR(std::stod(m.at("av_min_gap_m")), std::stod(av.at("min_gap_m")), 1e-12);
    EXPECT_EQ(m.at("filter_interventions"), av.at("safety_filter_interventions"));
    EXPECT_FALSE(m.at("followers_oscillation_mps").empty());
}

// --duration is a cap: a drive shorter than it runs whole. Before, every run of such a drive failed
// (`run` refuses a duration beyond the lead profile) and the benchmark exited 1 with failed points.
TEST(PlatoonBenchmark, DurationLongerThanADriveRunsTheWholeDrive) {
    const fs::path dir = fresh_dir("platoon-benchmark-cap");
    const fs::path out = dir / "out";
    const auto r = run_cli({"platoon-benchmark", "--out", out.string(), "--lead-profiles", short_drive(dir, 20).string(),
                            "--sizes", "5", "--controllers", "idm", "--duration", "60", "--workers", "1", "--no-plots",
                            "--progress", "lines"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto rows = lines_of(read_file(out / "platoon_benchmark.csv"));
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_NE(rows[1].find(",ok,"), std::string::npos) << rows[1];
    const std::string ticks = rows[1].substr(rows[1].rfind(',') + 1);
    EXPECT_NEAR(std::stod(ticks) * 0.033, 20.0, 0.1) << "the whole 20 s drive at SUMO's 0.033 s: " << rows[1];
    EXPECT_FALSE(fs::exists(out / "failed"));
}

TEST(PlatoonBenchmark, BadInputIsOneLineExitTwoAndWritesNothing) {
    const fs::path dir = fresh_dir("platoon-benchmark-bad");
    const fs::path out = dir / "out";
    const std::string kDrive = short_drive(dir, 20).string();
    struct Case {
        std::vector<std::string> extra;
        std::string expected;
    };
    const std::vector<Case> cases = {
        {{"--lead-profiles", (dir / "missing.csv").string()}, "missing.csv"},
        {{"--controllers", "idm,warp_drive"}, "--controllers: unknown controller 'warp_drive'"},
        {{"--controllers", "lstm@2"}, "--controllers: 'lstm@2': phi outside [0, pi/2]"},
        {{"--sizes", "5,1"}, "--sizes: '1'"},
        {{"--idm-params", (dir / "nope.csv").string()}, "nope.csv"},
        {{"--model", (dir / "none.l2dm").string()}, "--model: cannot read"},
        {{"--workers", "-1"}, "--workers"},
        {{"--plot-format", "gif"}, "--plot-format: expected png, svg or pdf"},
        {{"--plot-dpi", "many"}, "--plot-dpi: 'many' is not a number"},
        // Issue 13 point 2: the values passed on to the runs have run's limits, checked before any
        // run (--duration 1e12 failed every run, exit 1; --sizes 1000000 started building them).
        {{"--duration", "1e12"}, "--duration: 1000000000000 s is above the limit of 1000000 s"},
        {{"--sizes", "5,1000000"}, "--sizes: 1000000 vehicles is above the limit of 100000 vehicles"},
        {{"--workers", "100000"}, "--workers: 100000 processes is above the limit of 1024 processes"},
        // A break-it review: below one step every run failed, exit 1, with empty tables written.
        {{"--duration", "0.02"}, "--duration: 0.02 s is shorter than one step (the default --step-length 0.0333333 s)"},
        // A break-it review: duplicates ran again and counted twice in the medians; idm@pi/4 was a
        // row of its own for a controller that reads no phi; a file without a '*' row drove the
        // human-IDM AV as the built-in default IDM.
        {{"--sizes", "5,5"}, "--sizes: '5' is listed twice"},
        {{"--sizes", "5,"}, "--sizes: '' is not valid (a trailing comma)"},
        {{"--controllers", "idm,idm"}, "--controllers: 'idm' is listed twice"},
        {{"--controllers", "lstm,lstm@pi/4"}, "--controllers: 'lstm@pi/4': lstm at phi pi/4 is listed twice"},
        {{"--controllers", "idm@pi/4"}, "--controllers: 'idm@pi/4': idm reads no phi (give it without @PHI)"},
        {{"--lead-profiles", kDrive + "," + kDrive}, "--lead-profiles: " + kDrive + " is listed twice"},
        {{"--lead-profiles", kDrive + ","}, "--lead-profiles: an empty item in"},
        {{"--idm-params", (dir / "nostar.csv").string(), "--controllers", "idm"}, "nostar.csv: no '*' row, which the human-IDM AV (idm) drives as"},
    };
    test::write_text(dir / "nostar.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv3,30,1,1.5,2,1,4\n");
    for (const auto& c : cases) {
        std::vector<std::string> args{"platoon-benchmark", "--out", out.string()};
        args.insert(args.end(), c.extra.begin(), c.extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << c.expected << ": " << r.err;
        EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_FALSE(fs::exists(out)) << c.expected;
    }
    EXPECT_EQ(run_cli({"platoon-benchmark"}).exit_code, 2);
    const auto help = run_cli({"platoon-benchmark", "--help"});
    EXPECT_EQ(help.exit_code, 0);
    for (const char* s : {"--lead-profiles", "circles_test_", "circles_i24.csv", "--idm-params", "--sizes", "--duration", "[s]", "--workers",
                          "--controllers", "lstm@pi/4", "--model"})
        EXPECT_NE(help.out.find(s), std::string::npos) << s;
}

}  // namespace
}  // namespace l2d
