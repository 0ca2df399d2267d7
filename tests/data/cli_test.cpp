// `learn2drive data` and `learn2drive calibrate` as a user runs them (L2D_CLI spawned through
// the shell): exit code 2 and exactly one clear stderr line for malformed input; the lead
// profile format that `run` reads.
#include "bridge/scenario.h"
#include "tests/data/test_files.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

using l2d::data::test::openacc_file;
using l2d::data::test::write_temp;

struct Outcome {
    int exit_code;
    std::vector<std::string> stderr_lines;
    std::string stdout_text;
};

Outcome run_cli(const std::string& args) {
    const std::string out = write_temp("cli_stdout.txt", ""), err = write_temp("cli_stderr.txt", "");
    const std::string cmd = std::string("'") + L2D_CLI + "' " + args + " >'" + out + "' 2>'" + err + "'";
    const int status = std::system(cmd.c_str());
    Outcome o{WIFEXITED(status) ? WEXITSTATUS(status) : -1, {}, {}};
    std::ifstream e(err);
    for (std::string line; std::getline(e, line);) o.stderr_lines.push_back(line);
    std::ifstream s(out);
    std::ostringstream text;
    text << s.rdbuf();
    o.stdout_text = text.str();
    return o;
}

const char* kMeta = "Date,9,10,2019\nVehicle_order,A,B\nNumber_of_vehicles,2\nACC,0\nDistance_setting,\n";

TEST(DataCli, MalformedOpenAccFileExitsTwoWithOneLine) {
    const std::string path = write_temp("cli_bad.csv", std::string(kMeta) + "Time,Speed1,Speed2,IVS1\n0,1,1,5\n0.1,1,x1,5\n");
    for (const std::string cmd : {"data consistency --file ", "data lead-profile --out /tmp/never.csv --file ",
                                  "calibrate --out /tmp/never.csv --file "}) {
        const Outcome o = run_cli(cmd + "'" + path + "'");
        EXPECT_EQ(o.exit_code, 2) << cmd;
        ASSERT_EQ(o.stderr_lines.size(), 1u) << cmd;
        EXPECT_NE(o.stderr_lines[0].find(path + ":8: column 'Speed2': not a number 'x1'"), std::string::npos)
            << o.stderr_lines[0];
    }
}

TEST(DataCli, MalformedAredFileExitsTwoWithOneLine) {
    const std::string path = write_temp("cli_bad_ared.csv", "veh_id,timestamp,cam_velocity,leader_id\n1,0,5,nan\n");
    const Outcome o = run_cli("data consistency --file '" + path + "'");
    EXPECT_EQ(o.exit_code, 2);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find(path + ":1: ARED header has no column 'cam_leader_gap'"), std::string::npos)
        << o.stderr_lines[0];
}

TEST(DataCli, BadOptionsExitTwo) {
    EXPECT_EQ(run_cli("data lead-profile --file x.csv").exit_code, 2);  // --out missing
    EXPECT_EQ(run_cli("data nonsense").exit_code, 2);
    EXPECT_EQ(run_cli("calibrate --file '" + openacc_file("part22") + "' --out /tmp/x.csv --fit-fraction 1.5").exit_code, 2);
    const Outcome hole = run_cli("data lead-profile --file '" + openacc_file("part22") +
                                 "' --vehicle 7 --t0 5370.1 --t1 5400 --out /tmp/never.csv");
    EXPECT_EQ(hole.exit_code, 2);
    ASSERT_EQ(hole.stderr_lines.size(), 1u);
    EXPECT_NE(hole.stderr_lines[0].find("not inside one hole-free segment"), std::string::npos);
    // Found by a break-it review: NaN was taken as "not given", and t1 <= t0 was reported as a
    // vehicle with too little data.
    for (const std::string cmd : {"data lead-profile --out /tmp/never.csv", "calibrate --out /tmp/never.csv"})
        for (const auto& [window, expected] : std::vector<std::pair<std::string, std::string>>{
                 {"--t0 nan", "--t0: nan is not a finite time [s]"}, {"--t0 100 --t1 50", "--t1: 50 s is not after --t0 100 s"}}) {
            const Outcome o = run_cli(cmd + " --file '" + openacc_file("part22") + "' " + window);
            EXPECT_EQ(o.exit_code, 2) << cmd << " " << window;
            ASSERT_EQ(o.stderr_lines.size(), 1u) << cmd << " " << window;
            EXPECT_NE(o.stderr_lines[0].find(expected), std::string::npos) << o.stderr_lines[0];
            EXPECT_FALSE(std::filesystem::exists("/tmp/never.csv"));
        }
}

TEST(DataCli, CirclesDriveLeadProfileAndCalibration) {
    const std::string dir = l2d::data::test::circles_dir() + "/";
    const std::string drive = dir + "2021-03-29-12-47-15_masterArray_0_4214.csv";
    const std::string other = dir + "2021-03-29-12-47-15_masterArray_1_4186.csv";
    const std::string test = dir + "2021-03-12-22-20-57_masterArray_1_6813.csv";  // a third drive
    // The ego's speed over the whole drive, across its radar target switches.
    const std::string profile = write_temp("circles_lead.csv", "");
    Outcome o = run_cli("data lead-profile --file '" + drive + "' --vehicle ego --out '" + profile + "'");
    ASSERT_EQ(o.exit_code, 0) << (o.stderr_lines.empty() ? "" : o.stderr_lines[0]);
    EXPECT_NE(o.stdout_text.find("(4214 samples, 421.3 s, vehicle ego)"), std::string::npos) << o.stdout_text;
    std::ifstream in(profile);
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    EXPECT_EQ(header, "t_s,speed_mps");
    EXPECT_EQ(first, "0.0000,33.1837");  // 119.46 km/h
    // The ego follows radar targets in turn, pooled into one row named after all of them (the last
    // one alone named it, a break-it review).
    o = run_cli("data consistency --file '" + drive + "'");
    ASSERT_EQ(o.exit_code, 0);
    EXPECT_NE(o.stdout_text.find(" leaders (radar1 ... radar"), std::string::npos) << o.stdout_text;
    // 2-vehicle data: v2 = ego is fitted on one drive, held out on the second, reported on a third;
    // '*' = the v2 fit. One file as both held out and test is refused (the test table was the
    // held-out data again, a break-it review).
    const std::string params = write_temp("circles_params.csv", "");
    const std::string base = "calibrate --vehicles 2 --v0-max 45 --grid-points 2 --refine-starts 1 --threads 1 --file '" +
                             drive + "' --holdout-file '" + other + "' --out '" + params + "'";
    o = run_cli(base + " --test-file '" + other + "'");
    EXPECT_EQ(o.exit_code, 2);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--test-file " + other + ": is given twice (also as --holdout-file; each file once)"),
              std::string::npos) << o.stderr_lines[0];
    // --out with a Markdown name: the CSV would have been x.md and the table x.md.md.
    o = run_cli("calibrate --vehicles 2 --file '" + drive + "' --out '" + params + ".md'");
    EXPECT_EQ(o.exit_code, 2);
    ASSERT_EQ(o.stderr_lines.size(), 1u);
    EXPECT_NE(o.stderr_lines[0].find("--out " + params + ".md: is the parameters' CSV file"), std::string::npos)
        << o.stderr_lines[0];
    EXPECT_FALSE(std::filesystem::exists(params + ".md"));
    o = run_cli(base + " --test-file '" + test + "'");
    ASSERT_EQ(o.exit_code, 0) << (o.stderr_lines.empty() ? "" : o.stderr_lines[0]);
    EXPECT_NE(o.stdout_text.find("v2 test: "), std::string::npos) << o.stdout_text;
    std::ifstream p(params);
    std::vector<std::string> rows;
    for (std::string line; std::getline(p, line);)
        if (line.rfind("#", 0) != 0) rows.push_back(line);
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[1].substr(0, 3), "v2,");
    EXPECT_EQ(rows[2], "*," + rows[1].substr(3));
    l2d::ScenarioOptions options;
    l2d::load_idm_params_file(params, options);
    EXPECT_LE(options.default_idm.v0_mps, 45.0);
    // Option conflicts.
    EXPECT_EQ(run_cli("calibrate --vehicles 2 --file '" + drive + "' --test-file '" + other + "' --out /tmp/never.csv").exit_code, 2);
    EXPECT_EQ(run_cli("calibrate --vehicles 2 --file '" + drive + "' --holdout-file '" + other +
                      "' --fit-fraction 0.5 --out /tmp/never.csv").exit_code,
              2);
}

TEST(DataCli, HelpListsOptionsWithUnits) {
    const Outcome o = run_cli("calibrate --help");
    EXPECT_EQ(o.exit_code, 0);
    EXPECT_NE(o.stdout_text.find("--dt"), std::string::npos);
    EXPECT_NE(o.stdout_text.find("[s]"), std::string::npos);
    EXPECT_NE(run_cli("data lead-profile --help").stdout_text.find("[s, data clock]"), std::string::npos);
}

TEST(DataCli, LeadProfileStartsAtZeroWithTheRunHeader) {
    const std::string out = write_temp("lead.csv", "");
    const Outcome o = run_cli("data lead-profile --file '" + openacc_file("part22") +
                              "' --vehicle 2 --t0 5400 --t1 5460 --dt 0.0333333333333333 --out '" + out + "'");
    ASSERT_EQ(o.exit_code, 0) << (o.stderr_lines.empty() ? "" : o.stderr_lines[0]);
    std::ifstream in(out);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "t_s,speed_mps");
    std::getline(in, line);
    EXPECT_EQ(line.substr(0, 7), "0.0000,");
    int rows = 1;
    double last_t = 0, speed = 0;
    char comma = 0;
    for (; std::getline(in, line); ++rows) {
        std::istringstream(line) >> last_t >> comma >> speed;
        EXPECT_GE(speed, 0.0);
        EXPECT_LE(speed, 25.0);
    }
    EXPECT_EQ(rows, 1801);
    EXPECT_NEAR(last_t, 60.0, 1e-3);
    EXPECT_TRUE(std::ifstream(out + ".provenance.md").good());
}

TEST(DataCli, CalibrateWritesTheFileThatRunReads) {
    const std::string params = write_temp("params.csv", "");
    const Outcome o = run_cli("calibrate --file '" + openacc_file("part22") +
                              "' --grid-points 2 --refine-starts 1 --out '" + params + "'");
    ASSERT_EQ(o.exit_code, 0) << (o.stderr_lines.empty() ? "" : o.stderr_lines[0]);
    l2d::ScenarioOptions options;
    l2d::load_idm_params_file(params, options);  // the reader of `run --idm-params`
    EXPECT_EQ(options.idm_by_vehicle.size(), 4u);
    for (const char* v : {"v2", "v3", "v4", "v5"}) EXPECT_TRUE(options.idm_by_vehicle.count(v)) << v;
    // '*' = element-wise median of v3..v5: for three fits, one of them and between the others.
    std::vector<double> tau{options.idm_by_vehicle["v3"].tau_s, options.idm_by_vehicle["v4"].tau_s,
                            options.idm_by_vehicle["v5"].tau_s};
    std::sort(tau.begin(), tau.end());
    EXPECT_EQ(options.default_idm.tau_s, tau[1]);
    std::ifstream table(params.substr(0, params.size() - 4) + ".md");
    std::ostringstream md;
    md << table.rdbuf();
    EXPECT_NE(md.str().find("| v3 | 4 |"), std::string::npos) << md.str();
}

}  // namespace

namespace {

// Issue 13 point 5: the files data lead-profile and calibrate write are checked before any data is
// read: a regular file or nothing yet, not a device or folder, not an input, not another output.
TEST(DataCli, OutputPathsAreRegularFilesNotInputsNorEachOther) {
    const std::string input = openacc_file("part22");
    const std::string probe = write_temp("cli_outputs_probe.txt", "");
    const std::string folder = probe.substr(0, probe.rfind('/'));  // the tests' own temp folder
    const std::string same = folder + "/same.csv";
    const std::pair<std::string, std::string> cases[] = {
        {"data lead-profile --file '" + input + "' --out /dev/full", "--out: /dev/full exists and is not a regular file"},
        {"data lead-profile --file '" + input + "' --out '" + folder + "'", "exists and is not a regular file (a folder)"},
        {"data lead-profile --file '" + input + "' --out '" + input + "'", "is an input (--file) and would be overwritten"},
        {"data lead-profile --file '" + input + "' --out '" + folder + "/none/p.csv'", "--out: folder "},
        {"calibrate --file '" + input + "' --out '" + same + "' --table '" + same + "'", "--table: " + same + " is also --out"},
        {"calibrate --file '" + input + "' --out /dev/null", "--out: /dev/null exists and is not a regular file"},
        {"calibrate --file '" + input + "' --out x.csv --table '" + input + "'", "is an input (--file)"},
    };
    for (const auto& [cmd, expect] : cases) {
        const Outcome o = run_cli(cmd);
        EXPECT_EQ(o.exit_code, 2) << cmd;
        ASSERT_EQ(o.stderr_lines.size(), 1u) << cmd;
        EXPECT_NE(o.stderr_lines[0].find(expect), std::string::npos) << o.stderr_lines[0];
    }
    EXPECT_FALSE(std::filesystem::exists(same));
    EXPECT_FALSE(std::filesystem::exists("x.csv"));
}

}  // namespace
