// End-to-end tests of `learn2drive run` as a user runs it: exit codes, one-line errors naming
// the file or option, no partial outputs, determinism, --config, FCD passthrough, libtraci.
#include "common/csv.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <regex>

namespace l2d {
namespace {

namespace fs = std::filesystem;
using test::files_in;
using test::fresh_dir;
using test::read_file;
using test::run_cli;
using test::write_text;

const std::string kSmooth = std::string(L2D_SOURCE_DIR) + "/data/lead_profiles/synthetic_smooth.csv";
/// A lane of tests/bridge/sumo_game_highway's network.
const char* const kHighwayLane = "145354574_0";

int count_lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

struct BadCase {
    std::string name;
    std::vector<std::string> args;  // --out is added
    std::string expect;             // substring of the one error line
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, OneLineNamingTheProblemExitTwoAndNoOutputs) {
    const BadCase& c = GetParam();
    const fs::path dir = fresh_dir("bad-" + c.name);
    fs::create_directories(dir);
    write_text(dir / "noheader.csv", "0,10\n1,10\n");
    write_text(dir / "text.csv", "t_s,speed_mps\n0,10\n1,ten\n");
    write_text(dir / "nan.csv", "t_s,speed_mps\n0,10\n1,NaN\n");
    write_text(dir / "order.csv", "t_s,speed_mps\n0,10\n2,10\n1,10\n");
    write_text(dir / "negative.csv", "t_s,speed_mps\n0,10\n1,-1\n");
    write_text(dir / "idm.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv3,30,1,1.5,2,1,nan\n");
    write_text(dir / "lead_row.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv1,30,1,1.5,2,1,4\n");
    write_text(dir / "no_star.csv", "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\nv4,30,1,1.5,2,1,4\nd1,30,1,1.5,2,1,4\n");
    write_text(dir / "binary.csv", std::string("\x01\x02\x1b[31m\xff\xfe\x00z\n0,10\n", 17));
    write_text(dir / "not_executable", "#!/bin/sh\nexit 0\n");
    write_text(dir / "fails_at_once", "#!/bin/sh\necho 'Error: cannot open display' >&2\nexit 1\n");
    fs::permissions(dir / "fails_at_once", fs::perms::owner_all);
    fs::create_directories(dir / "a_folder");
    write_text(dir / "include.cfg", "config = " + (dir / "help.cfg").string() + "\n");
    write_text(dir / "help.cfg", "duration = 1\nhelp = 1\n");
    std::vector<std::string> args{"run", "--duration", "5"};
    for (std::string a : c.args) {
        a = std::regex_replace(a, std::regex("DIR"), dir.string());
        args.push_back(a);
    }
    const fs::path out = dir / "out";
    if (std::find(c.args.begin(), c.args.end(), "--out") == c.args.end()) {
        args.push_back("--out");
        args.push_back(out.string());
    }
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(files_in(out).empty()) << "partial outputs left in " << out;
    // Issue 13 point 8: whatever the user's bytes, the message is printable (ends in one newline).
    for (std::size_t i = 0; i + 1 < r.err.size(); ++i) {
        const auto byte = static_cast<unsigned char>(r.err[i]);
        ASSERT_TRUE(byte >= 0x20 && byte != 0x7f) << "raw byte " << int(byte) << " at " << i << " in: " << r.err;
    }
}

INSTANTIATE_TEST_SUITE_P(
    Run, BadInput,
    ::testing::Values(
        BadCase{"missing_file", {"--lead-profile", "DIR/none.csv"}, "none.csv: cannot open"},
        BadCase{"unreadable_dir", {"--lead-profile", "DIR"}, "tmp-bad-unreadable_dir: is a directory"},
        BadCase{"no_header", {"--lead-profile", "DIR/noheader.csv"}, "noheader.csv:1: expected header 't_s,speed_mps'"},
        BadCase{"non_numeric", {"--lead-profile", "DIR/text.csv"}, "text.csv:3: column 'speed_mps' is not a number"},
        BadCase{"nan_cell", {"--lead-profile", "DIR/nan.csv"}, "nan.csv:3: column 'speed_mps' is not finite"},
        BadCase{"time_not_increasing", {"--lead-profile", "DIR/order.csv"}, "order.csv:4: time t_s is not increasing"},
        BadCase{"negative_speed", {"--lead-profile", "DIR/negative.csv"}, "negative.csv:3: negative speed"},
        BadCase{"bad_idm_params", {"--idm-params", "DIR/idm.csv"}, "idm.csv:2: column 'delta' is not finite"},
        BadCase{"idm_row_for_the_lead", {"--idm-params", "DIR/lead_row.csv"}, "lead_row.csv: vehicle 'v1' replays a speed profile (the lead); no IDM drives it"},
        BadCase{"idm_rows_without_star_on_a_sumo_road", {"--scenario", "freeway", "--idm-params", "DIR/no_star.csv"},
                "no_star.csv: freeway has no numbered vehicles, so only a '*' row applies (it drives every human), "
                "and the file has none (rows v4, d1)"},
        BadCase{"unknown_controller", {"--controller", "telepathy"}, "unknown controller 'telepathy'"},
        BadCase{"empty_controller", {"--controller", ""}, "--controller: empty"},
        // A model file for a controller that reads none was silently ignored.
        BadCase{"model_for_idm", {"--controller", "idm", "--model", "DIR/text.csv"},
                "--model: controller 'idm' reads no model file (only lstm reads one)"},
        BadCase{"model_for_the_default_controller", {"--model", "DIR/text.csv"},
                "--model: controller 'idm' reads no model file (only lstm reads one)"},
        BadCase{"unknown_scenario", {"--scenario", "highway"}, "--scenario: unknown scenario 'highway'"},
        BadCase{"unknown_engine", {"--engine", "carla"}, "--engine: unknown engine 'carla'"},
        BadCase{"av_out_of_range", {"--av", "7"}, "--av: position 7 is out of range 2..5"},
        BadCase{"av_not_a_number", {"--av", "2,x"}, "--av: 'x' is not a vehicle position"},
        BadCase{"phi_too_large", {"--phi", "2"}, "--phi: 2 is outside [0, pi/2]"},
        BadCase{"phi_negative", {"--phi", "-0.1"}, "--phi: -0.1 is outside [0, pi/2]"},
        BadCase{"phi_garbage", {"--phi", "half"}, "--phi: cannot read 'half'"},
        BadCase{"unwritable_out", {"--out", "/proc/l2d-out"}, "--out: cannot write in /proc: "},
        BadCase{"out_is_a_file", {"--out", "DIR/text.csv"}, "exists and is not a directory"},
        BadCase{"sumo_load_failure", {"--sumo-arg=--no-such-option"},
                "SUMO failed to load scenario 'platoon': Error: On processing option '--no-such-option': No option with the name 'no-such-option' exists."},
        // Passed through, --end was ignored (the loop ran --duration) and --seed changed SUMO's draws
        // behind the manifest's seed.
        BadCase{"sumo_arg_sets_the_end", {"--sumo-arg=--end=10"}, "--sumo-arg: '--end=10' sets what the run sets itself; use --duration"},
        BadCase{"sumo_arg_sets_the_seed", {"--sumo-arg", "--seed", "--sumo-arg", "4"}, "use --seed"},
        // A break-it review: such files bypassed the run's inputs (inputs.sum, network/, output
        // redirection), and collision options failed as "already set" naming the user's file.
        BadCase{"sumo_arg_additional_files", {"--sumo-arg=--additional-files=DIR/text.csv"},
                "text.csv' sets what the run sets itself; use the .sumocfg's additional-files"},
        BadCase{"sumo_arg_log", {"--sumo-arg=--log=DIR/log.txt"}, "log.txt' sets what the run sets itself (the run writes SUMO's messages"},
        BadCase{"sumo_arg_collision_action", {"--sumo-arg=--collision.action=remove"},
                "--sumo-arg: '--collision.action=remove' sets what the run sets itself (the run sets it: warn"},
        // A break-it review: SUMO wrote the template into the working folder and ran nothing, and
        // the run failed blaming the scenario.
        BadCase{"sumo_arg_save_template", {"--sumo-arg=--save-template=t.xml"},
                "--sumo-arg: '--save-template=t.xml': SUMO would write a configuration template and run nothing"},
        BadCase{"sumo_arg_version", {"--sumo-arg=--version"}, "--sumo-arg: '--version': SUMO would print its version"},
        BadCase{"sumo_arg_help_synonym", {"--sumo-arg=-?"}, "--sumo-arg: '-?': SUMO would print its help and run nothing"},
        // The same list as a .sumocfg's (bridge/sumocfg.h refused_sumo_option).
        BadCase{"sumo_arg_save_configuration", {"--sumo-arg=-C=DIR/saved.sumocfg"},
                "saved.sumocfg': SUMO would write its configuration and run nothing (learn2drive run --save-sumocfg"},
        BadCase{"sumo_arg_mesosim", {"--sumo-arg=--mesosim"}, "--sumo-arg: '--mesosim': the bridge drives vehicles on lanes"},
        // A break-it review: SUMO waited for a TraCI client, the run hung without a word.
        BadCase{"sumo_arg_remote_port", {"--sumo-arg=--remote-port=9999"},
                "--sumo-arg: '--remote-port=9999': SUMO would wait for a TraCI client on that port"},
        BadCase{"sumo_arg_remote_port_item", {"--sumo-arg=--remote-port", "--sumo-arg=9999"},
                "--sumo-arg: '--remote-port': SUMO would wait for a TraCI client on that port"},
        BadCase{"sumo_arg_load_state", {"--sumo-arg=--load-state=DIR/text.csv"},
                "text.csv': the vehicles a saved state brings are not tracked"},
        // An AV start at the end: no AV took over, and the outputs still called them AVs.
        BadCase{"av_start_at_the_end", {"--av-start", "5"}, "--av-start: 5 s is not below the duration (5 s, --duration): no AV would take over"},
        BadCase{"sumo_arg_writes_outside_out", {"--sumo-arg=--tripinfo-output=/tmp/x.xml"},
                "--sumo-arg: '--tripinfo-output=/tmp/x.xml' would write outside --out; use --sumo-output tripinfo-output"},
        // A break-it review: the fcd message pointed to "--sumo-output fcd-output", which is refused,
        // and a second --sumo-output of one name failed in SUMO, blaming the scenario.
        BadCase{"sumo_arg_fcd_output", {"--sumo-arg=--fcd-output=x.xml"},
                "would write outside --out; use --fcd (OUT/fcd.xml; --fcd-output FILE also copies it)"},
        BadCase{"sumo_arg_unlisted_output", {"--sumo-arg=--battery-output=b.xml"},
                "would write outside --out; battery-output is not among the outputs --sumo-output writes"},
        BadCase{"sumo_output_twice", {"--sumo-output", "collision-output", "--sumo-output", "collision-output"},
                "--sumo-output: collision-output is given twice"},
        BadCase{"fcd_unwritable", {"--fcd-output", "/proc/none/fcd.xml"}, "--fcd-output: folder /proc/none does not exist"},
        BadCase{"unknown_option", {"--colour", "red"}, "unrecognised option '--colour'"},
        BadCase{"bad_controller_param", {"--controller", "linear_acc", "--controller-param", "k_gap_ps2=fast"},
                "--controller-param: 'k_gap_ps2=fast'"},
        BadCase{"missing_config", {"--config", "DIR/none.cfg"}, "none.cfg: cannot open --config file: No such file"},
        // Issue 14 point 6: the metrics window opens within [0, duration) (here 5 s).
        BadCase{"metrics_from_negative", {"--metrics-from=-1"},
                "--metrics-from: -1 s must be finite, >= 0 and below the duration (5 s)"},
        BadCase{"metrics_from_at_duration", {"--metrics-from", "5"}, "--metrics-from: 5 s must be finite"},
        BadCase{"metrics_from_after_duration", {"--metrics-from", "7.5"}, "--metrics-from: 7.5 s must be finite"},
        BadCase{"metrics_from_not_finite", {"--metrics-from", "inf"}, "--metrics-from"},
        BadCase{"metrics_from_text", {"--metrics-from", "warm"}, "--metrics-from"},
        // Issue 14 point 4 / issue 13 F10: a step the LSTM cannot run at is refused before the run.
        BadCase{"lstm_one_second_step", {"--controller", "lstm", "--step-length", "1"},
                "--step-length: controller 'lstm': engine step 1 s does not fit the model's step 0.1 s"},
        // Issue 13 point 8 (F18): the user's raw bytes are echoed escaped, in the file and in an option.
        BadCase{"binary_lead_profile", {"--lead-profile", "DIR/binary.csv"}, "\\x01\\x02\\x1b[31m\\xff\\xfe\\x00z"},
        BadCase{"escape_in_option", {"--controller", "\x1b[2Jevil"}, "unknown controller '\\x1b[2Jevil'"},
        BadCase{"escape_in_option_value", {"--seed", "\x1b]0;x\x07"}, "the argument ('\\x1b]0;x\\x07') for option '--seed'"},
        // Issue 13 F21: a SUMO program for --gui that is not there, cannot run, or exits at once.
        BadCase{"gui_binary_missing", {"--gui", "--sumo-binary", "DIR/no-such-sumo"}, "--sumo-binary: '"},
        BadCase{"gui_binary_not_executable", {"--gui", "--sumo-binary", "DIR/not_executable"}, "is not an executable program"},
        BadCase{"gui_binary_not_in_path", {"--gui", "--sumo-binary", "no-such-sumo-gui"}, "'no-such-sumo-gui' is not an executable program in PATH"},
        BadCase{"gui_binary_exits", {"--gui", "--sumo-binary", "DIR/fails_at_once"},
                "exited with status 1 before accepting the TraCI connection (Error: cannot open display)"},
        BadCase{"gui_binary_false", {"--gui", "--sumo-binary", "/bin/false"}, "--gui: /bin/false exited with status 1"},
        // Issue 13 F20: a configuration file's include and help lines were ignored silently.
        BadCase{"config_include", {"--config", "DIR/include.cfg"}, "include.cfg: 'config' is a command-line option only"},
        BadCase{"config_help", {"--config", "DIR/help.cfg"}, "help.cfg: 'help' is a command-line option only"},
        BadCase{"config_is_a_folder", {"--config", "DIR/a_folder"}, "a_folder: is a directory, not a regular file (--config file)"},
        // Issue 13 point 5 (F9): --fcd-output is a regular file, outside --out.
        BadCase{"fcd_is_a_folder", {"--fcd-output", "DIR/a_folder"}, "--fcd-output: "},
        BadCase{"fcd_is_a_device", {"--fcd-output", "/dev/full"}, "--fcd-output: /dev/full exists and is not a regular file"},
        // Found by a break-it review: each of these ran (exit 0, or SUMO's error on the user's
        // sumocfg, or the FCD path noticed only after the whole run).
        BadCase{"fcd_folder_unwritable", {"--fcd-output", "/proc/fcd.xml"}, "--fcd-output: cannot write in folder /proc: "},
        BadCase{"demand_nan", {"--demand", "nan"}, "--demand: must be >= 0"},
        BadCase{"demand_negative", {"--demand=-5"}, "--demand: must be >= 0"},
        BadCase{"seed_negative", {"--seed=-1"}, "--seed: must be an integer in [0, 2147483647]"},
        BadCase{"seed_above_sumo", {"--seed", "2147483648"}, "--seed: must be an integer in [0, 2147483647]"},
        BadCase{"av_ids_twice", {"--scenario", "freeway", "--av-ids", "main.3,main.3"}, "--av-ids: 'main.3' is listed twice"},
        BadCase{"av_ids_trailing_comma", {"--scenario", "freeway", "--av-ids", "main.3,"}, "--av-ids: empty id in 'main.3,'"},
        BadCase{"controller_param_twice", {"--controller", "linear_acc", "--controller-param", "k_gap_ps2=0.1",
                                           "--controller-param", "k_gap_ps2=0.2"}, "--controller-param: 'k_gap_ps2' is given twice"},
        BadCase{"controller_param_of_no_controller", {"--controller", "idm", "--controller-param", "folower_stopper.r_mps=4"},
                "--controller-param: 'folower_stopper.r_mps=4': unknown controller 'folower_stopper' (known: follower_stopper"},
        // Checked also when that controller does not run (a misspelt name went unnoticed in every point).
        BadCase{"controller_param_scoped_unknown_name", {"--controller", "idm", "--controller-param", "follower_stopper.r_windw_s=3"},
                "--controller-param: 'follower_stopper.r_windw_s=3': controller 'follower_stopper' has no parameter 'r_windw_s'"},
        BadCase{"sumo_arg_output_prefix", {"--scenario", "ring2", "--sumo-arg=--output-prefix=foo_"},
                "--sumo-arg: '--output-prefix=foo_' sets what the run sets itself (the run's outputs keep their names)"},
        BadCase{"sumo_arg_input_without_value", {"--scenario", "ring2", "--sumo-arg=--weight-files"},
                "--sumo-arg: '--weight-files' has no value: give --sumo-arg=--weight-files=FILE"},
        BadCase{"replay_twice", {"--replay", "3=" + kSmooth, "--replay", "3=" + kSmooth}, "--replay: position 3 is given twice"},
        BadCase{"lead_profile_on_a_ring", {"--scenario", "ring", "--lead-profile", kSmooth},
                "--lead-profile: scenario 'ring' has no lead that replays a profile"},
        // A README review: options of another scenario ran with exit 0 and were ignored.
        BadCase{"perturbation_on_a_platoon", {"--perturbation", "0.5"},
                "--scenario platoon: --ring-length, --perturbation, --lanes and --demand do not apply"},
        BadCase{"lanes_on_a_ring", {"--scenario", "ring", "--lanes", "2"},
                "--scenario ring: --lanes, --demand, --initial-gap and --replay do not apply"},
        BadCase{"perturbation_on_ring2", {"--scenario", "ring2", "--perturbation", "1"},
                "--scenario ring2: --av, --initial-gap, --replay, --perturbation and --demand do not apply"},
        BadCase{"duration_below_a_step", {"--step-length", "10"}, "--duration: 5 s is shorter than one step (--step-length 10 s)"}),
    [](const auto& param_info) { return param_info.param.name; });

TEST(RunCli, HelpListsOptionsWithUnits) {
    const auto r = run_cli({"run", "--help"});
    EXPECT_EQ(r.exit_code, 0);
    for (const char* s : {"--scenario", "--vehicles", "--ring-length", "[m]", "--av", "--controller", "--phi", "[rad]",
                          "--lead-profile", "--idm-params", "--engine", "--duration", "[s]", "--seed", "--out",
                          "--no-safety-filter", "--sensor-noise", "--fcd-output", "--gui", "--config"})
        EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

std::string manifest_without_times(const fs::path& path) {
    std::string m = read_file(path);
    m = std::regex_replace(m, std::regex("\"(start|end)_time\": \"[^\"]*\""), "\"$1_time\": \"\"");
    return std::regex_replace(m, std::regex("\"out\": \"[^\"]*\""), "\"out\": \"\"");
}

/// Shipped files of a data folder with the given extension, sorted ("" when the folder is absent).
std::vector<std::string> shipped(const std::string& folder, const std::string& ext) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(std::string(L2D_SOURCE_DIR) + "/data/" + folder))
        if (e.path().extension() == ext) out.push_back(e.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

TEST(RunCli, EveryShippedHumanModelDrivesEveryShippedLeadProfile) {
    // No refusal because a lead is faster than a human's v0 (the platoon's initial state handles
    // it, bridge/platoon_scenario.cpp), and no collision, in both engines; "" = default humans.
    // Each file drives a platoon with every vehicle it has a row for (rollout_mixed.csv: v3-v7) and
    // every driver of its population (circles_i24_drivers.csv: d1-d9).
    std::vector<std::string> models = shipped("idm_params", ".csv");
    const std::vector<std::string> leads = shipped("lead_profiles", ".csv");
    ASSERT_GE(models.size(), 2u);
    ASSERT_GE(leads.size(), 5u);
    models.push_back("");
    int runs = 0;
    for (const std::string engine : {"euler", "sumo"})
        for (const auto& model : models)
            for (const auto& lead : leads) {
                const fs::path out = fresh_dir("every-" + engine + "-" + std::to_string(runs));
                std::vector<std::string> args{"run", "--engine", engine, "--lead-profile", lead, "--duration", "20",
                                              "--out", out.string()};
                if (!model.empty()) {
                    // A platoon long enough for every vehicle the file has a row for and every
                    // driver of its population (humans from v3: d1..dN), at least 5.
                    ScenarioOptions rows;  // the project's own reader of the file
                    load_idm_params_file(model, rows);
                    int vehicles = std::max(5, 2 + static_cast<int>(rows.driver_idm.size()));
                    for (const auto& [id, p] : rows.idm_by_vehicle) vehicles = std::max(vehicles, std::stoi(id.substr(1)));
                    args.insert(args.end(), {"--idm-params", model, "--vehicles", std::to_string(vehicles)});
                }
                const auto r = run_cli(args);
                EXPECT_EQ(r.exit_code, 0) << engine << " " << model << " " << lead << ": " << r.err;
                ++runs;
            }
    std::cout << runs << " runs\n";
}

// The shipped IDM files all have per-vehicle or driver rows besides their '*' row; freeway and ring2
// (no numbered vehicles) refused every one ("vehicle 'v2' is not in the scenario", "driver rows ...
// apply to the platoon and ring"), so the freeway-calibrated circles_i24.csv needed hand-editing (a
// documentation-truth review). Now the '*' row drives every human, one note names the rows left
// out, and the manifest records the file.
TEST(RunCli, SumoRoadsTakeAnIdmFilesStarRowAndNameTheRowsLeftOut) {
    struct Case {
        const char *scenario, *file, *rows, *v0;
    };
    for (const Case& c : {Case{"freeway", "circles_i24.csv", "rows v2 left out", "38.766"},
                          Case{"ring2", "circles_i24_drivers.csv", "rows d1, d2, d3, d4, d5, d6, d7, d8, d9 left out", ""},
                          Case{"ring2", "openacc_part22.csv", "rows v2, v3, v4, v5 left out", ""}}) {
        const std::string file = std::string(L2D_SOURCE_DIR) + "/data/idm_params/" + c.file;
        const fs::path out = fresh_dir(std::string("sumo-road-idm-") + c.scenario + "-" + c.file);
        std::vector<std::string> args{"run", "--scenario", c.scenario, "--duration", "2", "--idm-params", file, "--out",
                                      out.string()};
        if (std::string(c.scenario) == "ring2") args.insert(args.end(), {"--vehicles", "8"});
        const auto r = run_cli(args);
        ASSERT_EQ(r.exit_code, 0) << c.scenario << " " << c.file << ": " << r.err;
        EXPECT_NE(r.err.find("learn2drive run: --idm-params " + file + ": " + c.scenario +
                             " has no numbered vehicles: its * row drives every human; " + c.rows),
                  std::string::npos)
            << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << "one note: " << r.err;
        EXPECT_NE(read_file(out / "manifest.json").find("\"idm-params\": \"" + file + "\""), std::string::npos);
        if (*c.v0) {
            bool found = false;  // the humans' vType carries the '*' row's v0 as maxSpeed
            for (const auto& f : files_in(out / "network"))
                if (read_file(f).find("maxSpeed=\"" + std::string(c.v0) + "\"") != std::string::npos) found = true;
            EXPECT_TRUE(found) << "no vType with maxSpeed " << c.v0 << " in " << out / "network";
        }
    }
}

// Issue 14 point 4: the LSTM (model step 0.1 s) at SUMO's 0.1 s step runs one network step per
// tick, follows its leader and keeps a sane gap.
TEST(RunCli, LstmRunsAtSumosTenthOfASecondStep) {
    const fs::path out = fresh_dir("lstm-0.1");
    const auto r = run_cli({"run", "--controller", "lstm", "--phi", "pi/4", "--step-length", "0.1", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string summary = read_file(out / "summary.csv");
    EXPECT_NE(summary.find("v2,av"), std::string::npos) << summary;
    EXPECT_NE(read_file(out / "manifest.json").find("\"dt_s\": 0.1"), std::string::npos);
}

// `run --phi pi/2` with a controller that reads no phi (the default idm AV) was silently the run at
// phi = 0: it says so, and gives the same outputs as at phi = 0; lstm, which reads phi, says nothing.
TEST(RunCli, APhiTheControllerDoesNotReadIsSaid) {
    std::vector<fs::path> outs;
    for (const char* phi : {"0", "pi/2"}) {
        outs.push_back(fresh_dir(std::string("unread-phi-") + (outs.empty() ? "0" : "1")));
        const auto r = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "10", "--phi", phi,
                                "--out", outs.back().string()});
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const bool said = r.err.find("learn2drive run: --phi pi/2: controller 'idm' reads no phi (only lstm reads "
                                     "it), so this run is the same at every phi\n") != std::string::npos;
        EXPECT_EQ(said, std::string(phi) != "0") << r.err;
    }
    EXPECT_EQ(read_file(outs[0] / "timeseries.csv"), read_file(outs[1] / "timeseries.csv"));
    const fs::path lstm = fresh_dir("unread-phi-lstm");
    const auto r = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "10", "--phi", "pi/2",
                            "--controller", "lstm", "--out", lstm.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err.find("reads no phi"), std::string::npos) << r.err;
}

TEST(RunCli, SameOptionsAndSeedGiveByteIdenticalOutputs) {
    for (const std::string engine : {"sumo", "euler"}) {
        std::vector<fs::path> outs;
        for (int k = 0; k < 2; ++k) {
            outs.push_back(fresh_dir("det-" + engine + std::to_string(k)));
            const auto r = run_cli({"run", "--engine", engine, "--lead-profile", kSmooth, "--duration", "20", "--seed",
                                    "7", "--sensor-noise", "0.2", "--controller", "follower_stopper",
                                    "--controller-param", "r_mps=11", "--out", outs.back().string()});
            ASSERT_EQ(r.exit_code, 0) << r.err;
        }
        EXPECT_EQ(read_file(outs[0] / "timeseries.csv"), read_file(outs[1] / "timeseries.csv")) << engine;
        EXPECT_EQ(read_file(outs[0] / "summary.csv"), read_file(outs[1] / "summary.csv")) << engine;
        EXPECT_EQ(manifest_without_times(outs[0] / "manifest.json"), manifest_without_times(outs[1] / "manifest.json"));
        // A different seed draws different sensor noise.
        const fs::path other = fresh_dir("det-" + engine + "-seed8");
        ASSERT_EQ(run_cli({"run", "--engine", engine, "--lead-profile", kSmooth, "--duration", "20", "--seed", "8",
                           "--sensor-noise", "0.2", "--controller", "follower_stopper", "--controller-param",
                           "r_mps=11", "--out", other.string()})
                      .exit_code,
                  0);
        EXPECT_NE(read_file(outs[0] / "timeseries.csv"), read_file(other / "timeseries.csv"));
    }
}

TEST(RunCli, ManifestRecordsOptionsEngineDtSeedVersionAndCommit) {
    const fs::path out = fresh_dir("manifest");
    const auto r = run_cli({"run", "--lead-profile", kSmooth, "--duration", "3", "--seed", "42", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string m = read_file(out / "manifest.json");
    for (const char* s : {"\"engine\": \"sumo\"", "\"dt_s\": 0.033", "\"seed\": 42", "\"engine_version\": \"SUMO 1.",
                          "\"git_commit\": \"", "\"start_time\": \"20", "\"end_time\": \"20", "\"sensor-noise\": \"0\"",
                          "\"controller\": \"idm\""})
        EXPECT_NE(m.find(s), std::string::npos) << s << "\n" << m;
    const std::string ts = read_file(out / "timeseries.csv");
    EXPECT_EQ(ts.substr(0, ts.find('\n')),
              "t_s,vehicle,role,position_m,speed_mps,accel_mps2,gap_m,leader_speed_mps,time_headway_s,ttc_s,"
              "fuel_rate_mgps");
    EXPECT_EQ(count_lines(ts), 1 + 5 * (91 + 1));  // llround(3 / 0.033) = 91 steps, plus t = 0
    // The three outputs, the checksums of its input (the default lead profile) and the road the run
    // used (network/: the .net.xml and the routes), nothing else.
    std::vector<std::string> files = files_in(out);
    std::sort(files.begin(), files.end());
    const std::vector<std::string> expected{(out / "inputs.sum").string(), (out / "manifest.json").string(), (out / "network").string(),
                                            (out / "network/platoon.net.xml").string(),
                                            (out / "network/platoon.rou.xml").string(), (out / "summary.csv").string(),
                                            (out / "timeseries.csv").string()};
    EXPECT_EQ(files, expected);
    for (const auto& e : fs::directory_iterator(out.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".manifest.staging-"), std::string::npos) << e.path();
}

/// A CSV file's rows (header excluded), read by the project's one CSV reader (common/csv.h).
std::vector<std::vector<std::string>> csv_rows(const fs::path& path) { return read_csv(path).rows; }

/// Speeds [m/s] of one vehicle in a run's timeseries.csv, in time order.
std::vector<double> speeds_of(const fs::path& out, const std::string& vehicle) {
    std::vector<double> v;
    for (const auto& c : csv_rows(out / "timeseries.csv"))
        if (c[1] == vehicle) v.push_back(std::stod(c[4]));
    return v;
}

// The human-IDM AV (--controller idm) drives with the --idm-params row of its own id, else the
// file's '*' row, and an explicit --controller-param wins over the file; the manifest records
// what the AV used. (It ignored the file and kept the controller's defaults.) The lead replays
// 7-13 m/s; the file's v2 (the AV) wants 5 m/s.
TEST(RunCli, IdmParamsFileDrivesTheHumanIdmAvUnlessAControllerParamOverridesIt) {
    const fs::path dir = fresh_dir("idm-av");
    const std::string header = "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n";
    write_text(dir / "own.csv", header + "v2,5,1,1.5,2,1,4\n*,30,1,1.5,2,1,4\n");
    write_text(dir / "star.csv", header + "*,5,1,1.5,2,1,4\n");
    const auto run = [&](const std::string& name, std::vector<std::string> extra) {
        std::vector<std::string> args{"run", "--engine", "euler", "--controller", "idm", "--lead-profile", kSmooth,
                                      "--duration", "40", "--vehicles", "3", "--out", (dir / name).string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
        return speeds_of(dir / name, "v2");
    };
    const std::vector<double> none = run("none", {});
    const std::vector<double> own = run("own", {"--idm-params", (dir / "own.csv").string()});
    const std::vector<double> star = run("star", {"--idm-params", (dir / "star.csv").string()});
    const std::vector<double> overridden =
        run("overridden", {"--idm-params", (dir / "own.csv").string(), "--controller-param", "v0_mps=30"});
    ASSERT_FALSE(none.empty());
    EXPECT_GT(none.back(), 6.5);  // follows the lead (>= 7 m/s)
    EXPECT_LT(own.back(), 5.2) << "the AV's own row (v0 = 5 m/s) was not used";
    EXPECT_LT(star.back(), 5.2) << "the '*' row (v0 = 5 m/s) was not used for the AV";
    EXPECT_EQ(overridden, none);  // v0_mps=30 given, the other fields equal to the defaults
    const std::string used = "\"av_controller_params\": \"v2: a_max_mps2=1 b_mps2=1.5 delta=4 s0_m=2 tau_s=1 v0_mps=";
    EXPECT_NE(read_file(dir / "own" / "manifest.json").find(used + "5\""), std::string::npos);
    EXPECT_NE(read_file(dir / "overridden" / "manifest.json").find(used + "30\""), std::string::npos);
    // Another controller keeps its parameters: the file changes only the humans.
    const auto other = run_cli({"run", "--engine", "euler", "--controller", "follower_stopper", "--lead-profile", kSmooth,
                             "--duration", "5", "--idm-params", (dir / "own.csv").string(), "--controller-param",
                             "r_mps=9", "--out", (dir / "fs").string()});
    ASSERT_EQ(other.exit_code, 0) << other.err;
    EXPECT_NE(read_file(dir / "fs" / "manifest.json").find("\"av_controller_params\": \"v2: r_mps=9\""), std::string::npos);
    // CONTROLLER.NAME=VALUE applies to that controller only (a sweep grid over controllers:
    // `controller-param = r_window_s=30` failed every point of another controller, a break-it review).
    for (const std::string controller : {"follower_stopper", "linear_acc"}) {
        const auto scoped = run_cli({"run", "--engine", "euler", "--controller", controller, "--lead-profile", kSmooth,
                                     "--duration", "5", "--controller-param", "follower_stopper.r_mps=9", "--out",
                                     (dir / ("scoped_" + controller)).string()});
        ASSERT_EQ(scoped.exit_code, 0) << controller << ": " << scoped.err;
        const std::string manifest = read_file(dir / ("scoped_" + controller) / "manifest.json");
        EXPECT_EQ(manifest.find("\"av_controller_params\": \"v2: r_mps=9\"") != std::string::npos, controller == "follower_stopper")
            << manifest;
    }
    // Without --controller the scope is the scenario's default AV controller (idm here); such an
    // item was dropped (a review of the change).
    const auto by_default = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "5",
                                     "--controller-param", "idm.v0_mps=25", "--out", (dir / "scoped_default").string()});
    ASSERT_EQ(by_default.exit_code, 0) << by_default.err;
    EXPECT_NE(read_file(dir / "scoped_default" / "manifest.json").find(used + "25\""), std::string::npos);
}

/// Per-vehicle figures recomputed from timeseries.csv rows with t_s >= from_s (the summary's
/// columns 2-8 and the tick count).
struct Recomputed {
    long long n = 0, n_headway = 0;
    double sum_v = 0, sum_v2 = 0, sum_energy = 0, min_gap = 1e300, sum_headway = 0, min_headway = 1e300;
};
std::map<std::string, Recomputed> recompute(const fs::path& timeseries, double from_s) {
    std::map<std::string, Recomputed> out;
    for (const auto& c : csv_rows(timeseries)) {
        if (std::stod(c[0]) < from_s - 1e-6) continue;
        Recomputed& r = out[c[1]];
        const double v = std::stod(c[4]), a = std::stod(c[5]);
        ++r.n;
        r.sum_v += v;
        r.sum_v2 += v * v;
        r.sum_energy += 0.5 * a * a;
        if (!c[6].empty()) r.min_gap = std::min(r.min_gap, std::stod(c[6]));
        if (!c[8].empty()) {
            ++r.n_headway;
            r.sum_headway += std::stod(c[8]);
            r.min_headway = std::min(r.min_headway, std::stod(c[8]));
        }
    }
    return out;
}

// Issue 14 point 6: --metrics-from S leaves the warm-up out of summary.csv. On a perturbed ring
// (waves form), every figure equals what timeseries.csv's rows with t >= S give (to the CSV's
// 6-decimal rounding), differs from the whole run's, and the manifest records S.
TEST(RunCli, MetricsFromLeavesTheWarmUpOutOfTheSummary) {
    const fs::path dir = fresh_dir("metrics-from");
    const std::vector<std::string> base{"run", "--engine", "euler", "--scenario", "ring", "--perturbation", "1",
                                        "--duration", "60"};
    std::vector<std::string> whole_args = base, window_args = base;
    whole_args.insert(whole_args.end(), {"--out", (dir / "whole").string()});
    window_args.insert(window_args.end(), {"--metrics-from", "20", "--out", (dir / "window").string()});
    ASSERT_EQ(run_cli(whole_args).exit_code, 0);
    const auto r = run_cli(window_args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double dt = 1.0 / 30.0;
    for (const auto& [name, from_s] : {std::pair<std::string, double>{"whole", 0.0}, {"window", 20.0}}) {
        const auto expected = recompute(dir / name / "timeseries.csv", from_s);
        const auto rows = csv_rows(dir / name / "summary.csv");
        ASSERT_EQ(rows.size(), 22u);
        for (const auto& c : rows) {
            SCOPED_TRACE(name + " " + c[0]);
            const Recomputed& e = expected.at(c[0]);
            const double n = static_cast<double>(e.n), mean = e.sum_v / n;
            EXPECT_NEAR(std::stod(c[2]), mean, 1e-6);
            EXPECT_NEAR(std::stod(c[3]), std::sqrt(std::max(0.0, e.sum_v2 / n - mean * mean)), 1e-5);
            EXPECT_NEAR(std::stod(c[4]), e.sum_energy / n, 1e-6);
            EXPECT_NEAR(std::stod(c[5]), e.min_gap, 1e-6);
            EXPECT_NEAR(std::stod(c[6]), e.sum_headway / static_cast<double>(e.n_headway), 1e-6);
            EXPECT_NEAR(std::stod(c[7]), e.min_headway, 1e-6);
            // The ticks in the window, less the run's last for a vehicle still there at the end.
            EXPECT_NEAR(std::stod(c[14]), (n - (c[13].empty() ? 1.0 : 0.0)) * dt, 1e-9) << "time_in_network_s";
        }
        if (name == "window") {
            EXPECT_EQ(expected.begin()->second.n, 1201) << "t = 20 .. 60 s at 1/30 s";
        }
    }
    // The warm-up matters on this ring: the figures move.
    const auto whole = csv_rows(dir / "whole" / "summary.csv");
    const auto window = csv_rows(dir / "window" / "summary.csv");
    int moved = 0;
    for (std::size_t i = 0; i < whole.size(); ++i) moved += std::abs(std::stod(whole[i][3]) - std::stod(window[i][3])) > 1e-3;
    EXPECT_GT(moved, 10) << "speed std over [20, 60] s differs from [0, 60] s";
    const std::string m = read_file(dir / "window" / "manifest.json");
    EXPECT_NE(m.find("\"metrics_from_s\": 20,"), std::string::npos) << m;
    EXPECT_NE(m.find("\"metrics-from\": \"20\""), std::string::npos) << m;
    EXPECT_NE(read_file(dir / "whole" / "manifest.json").find("\"metrics_from_s\": 0,"), std::string::npos);
}

// Safety-filter interventions count within the window; collisions over the whole run.
TEST(RunCli, MetricsFromCountsInterventionsInTheWindowAndCollisionsOverTheWholeRun) {
    const fs::path dir = fresh_dir("metrics-from-events");
    fs::create_directories(dir);
    write_text(dir / "stop.csv", "t_s,speed_mps\n0,20\n10,20\n12.5,0\n30,0\n");  // the lead brakes at 10-12.5 s
    const auto interventions = [&](const std::string& name, const std::vector<std::string>& extra) {
        std::vector<std::string> args{"run", "--engine", "euler", "--vehicles", "3", "--lead-profile",
                                      (dir / "stop.csv").string(), "--controller", "linear_acc", "--out",
                                      (dir / name).string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return std::stoll(csv_rows(dir / name / "summary.csv").at(1).at(10));
    };
    const long long whole = interventions("whole", {}), after = interventions("after", {"--metrics-from", "20"});
    EXPECT_GT(whole, 0) << "the filter acts while the lead brakes";
    EXPECT_EQ(after, 0) << "nothing to filter behind a lead at rest";
    EXPECT_EQ(interventions("before", {"--metrics-from", "5"}), whole);

    // Without the filter v2 collides at about 12 s: still counted with the window at 20 s, exit 3.
    const auto r = run_cli({"run", "--engine", "euler", "--vehicles", "3", "--lead-profile", (dir / "stop.csv").string(),
                            "--controller", "linear_acc", "--no-safety-filter", "--metrics-from", "20", "--out",
                            (dir / "raw").string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    EXPECT_EQ(csv_rows(dir / "raw" / "summary.csv").at(1).at(11), "1");
}

// Issue 14 point 8: manifest.json lists every option `run --help` prints, with its effective
// value (defaults included), and the input files as absolute paths (the user's spelling beside).
TEST(RunCli, ManifestListsEveryHelpOptionAndInputsAsAbsolutePaths) {
    const auto help = run_cli({"run", "--help"});
    ASSERT_EQ(help.exit_code, 0);
    std::set<std::string> names;
    const std::regex option_line("^  (?:-[a-zA-Z] \\[ )?--([a-z0-9-]+)");
    std::istringstream lines(help.out);
    for (std::string line; std::getline(lines, line);) {
        std::smatch m;
        if (std::regex_search(line, m, option_line)) names.insert(m[1]);
    }
    ASSERT_GE(names.size(), 45u) << help.out;
    for (const char* n : {"help", "metrics-from", "lead-profile", "sumocfg", "record-dir", "write-sumo-sources"})
        EXPECT_TRUE(names.count(n)) << n;

    // Relative spellings, from the test's working directory (the child's too).
    const fs::path dir = fresh_dir("manifest-paths");
    fs::create_directories(dir);
    const std::string lead = fs::relative(kSmooth).string();
    const std::string idm = fs::relative(std::string(L2D_SOURCE_DIR) + "/data/idm_params/openacc_part22.csv").string();
    const std::string config = (fs::relative(dir) / "run.cfg").string();
    ASSERT_NE(lead.front(), '/');
    write_text(config, "seed = 3\n");
    const auto r = run_cli({"run", "--engine", "euler", "--duration", "3", "--config", config, "--lead-profile", lead,
                            "--idm-params", idm, "--replay", "3=" + lead, "--out", (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string m = read_file(dir / "out" / "manifest.json");
    const auto object = [&m](const std::string& key) {
        std::map<std::string, std::string> entries;
        const auto from = m.find("\"" + key + "\": {");
        if (from == std::string::npos) return entries;
        const std::string body = m.substr(from, m.find('}', from) - from);
        const std::regex entry("\"([^\"]+)\": \"([^\"]*)\"");
        for (auto it = std::sregex_iterator(body.begin(), body.end(), entry); it != std::sregex_iterator(); ++it)
            entries[(*it)[1]] = (*it)[2];
        return entries;
    };
    const auto options = object("options");
    for (const auto& n : names) EXPECT_TRUE(options.count(n)) << "--" << n << " missing from manifest.json\n" << m;
    EXPECT_EQ(options.size(), names.size()) << "only options of run --help";
    for (const char* n : {"config", "lead-profile", "idm-params", "model"}) {
        EXPECT_EQ(options.at(n).front(), '/') << n << " = " << options.at(n);
        EXPECT_TRUE(fs::is_regular_file(options.at(n))) << n << " = " << options.at(n);
    }
    EXPECT_EQ(options.at("replay"), "3=" + fs::absolute(lead).lexically_normal().string());
    EXPECT_EQ(options.at("seed"), "3") << "from --config";
    for (const auto& [n, v] : std::map<std::string, std::string>{
             {"metrics-from", "0"}, {"perturbation", "0"}, {"controller", "idm"}, {"help", "false"},
             {"list-controllers", "false"}, {"no-safety-filter", "false"}, {"sumocfg", ""}, {"av", "2"}})
        EXPECT_EQ(options.at(n), v) << n;
    const auto given = object("paths_as_given");
    EXPECT_EQ(given.at("lead-profile"), lead);
    EXPECT_EQ(given.at("idm-params"), idm);
    EXPECT_EQ(given.at("config"), config);
    EXPECT_EQ(given.at("replay"), "3=" + lead);
    EXPECT_FALSE(given.count("model")) << "not given";
}

TEST(RunCli, ConfigFileSuppliesOptionsAndTheCommandLineWins) {
    const fs::path dir = fresh_dir("config");
    fs::create_directories(dir);
    write_text(dir / "run.cfg", "scenario = ring\nvehicles = 12\nring-length = 150\nengine = euler\nduration = 4\n");
    const auto r = run_cli({"run", "--config", (dir / "run.cfg").string(), "--vehicles", "10", "--out",
                            (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string summary = read_file(dir / "out" / "summary.csv");
    EXPECT_EQ(count_lines(summary), 1 + 10);  // the command line's 10, not the file's 12
    EXPECT_NE(read_file(dir / "out" / "manifest.json").find("\"ring-length\": \"150\""), std::string::npos);
}

// The repeatable options too: the command line's items replace the config's of the same key (a
// review: --controller-param r_window_s=20 over the config's r_window_s=10 was "'r_window_s' is
// given twice", exit 2); the config's other items stay. A sumo-arg option dropped so takes its
// value item with it. --sumo-arg=--time-to-teleport=SECONDS on a generated road replaces the run's
// -1 (SUMO failed to load: "A value for the option 'time-to-teleport' was already set").
TEST(RunCli, TheCommandLinesRepeatableItemsReplaceTheConfigsOfTheSameKey) {
    const fs::path dir = fresh_dir("config-repeatable");
    write_text(dir / "run.cfg", "controller = follower_stopper\nduration = 3\ncontroller-param = r_window_s=10\n"
                                "controller-param = r_mps=4\nsumo-arg = --max-depart-delay\nsumo-arg = 50\n"
                                "sumo-arg = --lateral-resolution=0.8\nsumo-arg = --time-to-teleport\nsumo-arg = -1\n"
                                "sumo-output = summary-output\n");
    const auto r = run_cli({"run", "--config", (dir / "run.cfg").string(), "--controller-param", "r_window_s=20",
                            "--sumo-arg=--max-depart-delay=70", "--sumo-arg=--time-to-teleport=300",
                            // Port 0 (off) as its own item was refused as set (the diff review).
                            "--sumo-arg=--remote-port", "--sumo-arg=0", "--sumo-output", "summary-output", "--out",
                            (dir / "out").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string manifest = read_file(dir / "out" / "manifest.json");
    EXPECT_NE(manifest.find("\"controller-param\": \"r_window_s=20,r_mps=4\""), std::string::npos) << manifest;
    EXPECT_NE(manifest.find("\"sumo-arg\": \"--max-depart-delay=70,--time-to-teleport=300,--remote-port,0,--lateral-resolution=0.8\""),
              std::string::npos) << manifest;
    EXPECT_NE(manifest.find("\"sumo-output\": \"summary-output\""), std::string::npos) << manifest;
    EXPECT_TRUE(fs::exists(dir / "out" / "sumo" / "summary.xml"));
    // Twice within one source is still an error.
    const auto twice = run_cli({"run", "--config", (dir / "run.cfg").string(), "--controller-param", "r_window_s=20",
                                "--controller-param", "r_window_s=30", "--out", (dir / "twice").string()});
    EXPECT_EQ(twice.exit_code, 2) << twice.err;
    EXPECT_NE(twice.err.find("'r_window_s' is given twice"), std::string::npos) << twice.err;
}

TEST(RunCli, CollisionsGiveExitCodeThreeAndAreInTheSummary) {
    const fs::path dir = fresh_dir("collision");
    fs::create_directories(dir);
    write_text(dir / "stop.csv", "t_s,speed_mps\n0,20\n10,20\n12.5,0\n30,0\n");
    for (const std::string engine : {"sumo", "euler"}) {
        const fs::path out = dir / engine;
        auto r = run_cli({"run", "--engine", engine, "--vehicles", "3", "--lead-profile", (dir / "stop.csv").string(),
                          "--controller", "linear_acc", "--no-safety-filter", "--out", out.string()});
        EXPECT_EQ(r.exit_code, 3) << r.err;
        EXPECT_NE(r.err.find("collision"), std::string::npos);
        const std::string summary = read_file(out / "summary.csv");
        // v2: 0 interventions, 1 collision (columns 11 and 12)
        EXPECT_NE(summary.find(",0,1,0,"), std::string::npos) << summary;
        r = run_cli({"run", "--engine", engine, "--vehicles", "3", "--lead-profile", (dir / "stop.csv").string(),
                     "--controller", "linear_acc", "--out", (dir / (engine + "-filtered")).string()});
        EXPECT_EQ(r.exit_code, 0) << r.err;
    }
}

// After a collision SUMO lets the colliding vehicle drive on through its leader; when it reaches
// the end of the road SUMO removes it. The run goes on to its duration with the others; the
// vehicle's row records when it arrived and its figures cover its time in the network.
TEST(RunCli, VehicleLeavingTheRoadAfterACollisionIsRecordedAndTheRunGoesOn) {
    const fs::path dir = fresh_dir("left-road");
    fs::create_directories(dir);
    write_text(dir / "lead.csv", "t_s,speed_mps\n0,5\n30,5\n");
    write_text(dir / "fast.csv", "t_s,speed_mps\n0,5\n1,30\n30,30\n");  // v2 at 30 m/s behind a 5 m/s lead
    const fs::path out = dir / "out";
    const auto r = run_cli({"run", "--vehicles", "3", "--lead-profile", (dir / "lead.csv").string(), "--replay",
                            "2=" + (dir / "fast.csv").string(), "--out", out.string()});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    const std::string manifest = read_file(out / "manifest.json");
    EXPECT_NE(manifest.find("\"ticks\": 909"), std::string::npos) << manifest;  // the whole 30 s: llround(30 / 0.033)
    std::istringstream summary(read_file(out / "summary.csv"));
    std::string line;
    std::getline(summary, line);
    int rows = 0;
    while (std::getline(summary, line)) {
        ++rows;
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
        while (cells.size() < 15) cells.push_back("");
        if (cells[0] != "v2") {
            EXPECT_EQ(cells[13], "") << "only v2 leaves the road: " << line;
            continue;
        }
        ASSERT_NE(cells[13], "") << "v2 has an arrival time: " << line;
        const double arrive = std::stod(cells[13]), in_network = std::stod(cells[14]);
        EXPECT_GT(arrive, 1.0);
        EXPECT_LT(arrive, 29.0);
        EXPECT_NEAR(in_network, arrive, 0.05) << "its figures cover its time in the network";
    }
    EXPECT_EQ(rows, 3);
    EXPECT_GT(count_lines(read_file(out / "timeseries.csv")), 100);
}

TEST(RunCli, FcdOutputIsPassedToSumo) {
    const fs::path out = fresh_dir("fcd"), copy = fresh_dir("fcd-copy");
    fs::create_directories(copy);
    const auto r = run_cli({"run", "--lead-profile", kSmooth, "--duration", "2", "--out", out.string(), "--fcd-output",
                            (copy / "fcd.xml").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const fs::path& file : {out / "fcd.xml", copy / "fcd.xml"}) {
        const std::string fcd = read_file(file);
        EXPECT_NE(fcd.find("<fcd-export"), std::string::npos) << file;
        EXPECT_NE(fcd.find("id=\"v5\""), std::string::npos) << file;
    }
    // F9: an FCD path among the run's own outputs, or one that is not a regular file, is refused before the run.
    for (const std::string& target : {(out / "timeseries.csv").string(), std::string("/dev/null")}) {
        const auto bad = run_cli({"run", "--lead-profile", kSmooth, "--duration", "2", "--out", out.string(),
                                  "--fcd-output", target});
        EXPECT_EQ(bad.exit_code, 2) << target;
        EXPECT_NE(bad.err.find("--fcd-output: "), std::string::npos) << bad.err;
    }
    EXPECT_NE(read_file(out / "fcd.xml").find("<fcd-export"), std::string::npos) << "the earlier run is left whole";
}

// --gui runs the same loop over libtraci; with sumo (not sumo-gui) as the program it runs headless,
// which exercises the whole libtraci path. The results must equal the libsumo run.
TEST(RunCli, LibtraciPathGivesTheSameResultsAsLibsumo) {
    const fs::path a = fresh_dir("libsumo"), b = fresh_dir("libtraci");
    ASSERT_EQ(run_cli({"run", "--lead-profile", kSmooth, "--duration", "10", "--out", a.string()}).exit_code, 0);
    const auto r = run_cli(
        {"run", "--lead-profile", kSmooth, "--duration", "10", "--gui", "--sumo-binary", "sumo", "--out", b.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_file(a / "summary.csv"), read_file(b / "summary.csv"));
    EXPECT_NE(read_file(b / "manifest.json").find("\"engine\": \"sumo-gui\""), std::string::npos);
}

// Issue 13 F1, F2: on a full disk the outputs were committed one after another (exit 2 left
// timeseries.csv, or it and summary.csv), a failed rerun left the new timeseries beside the old
// summary and manifest, and the error said "write failed" without the cause. A file-size limit
// plays the full disk here (writes past it fail with EFBIG, SIGXFSZ ignored as the disk's ENOSPC
// would not signal): the rerun exits 2 naming the cause, and the earlier run is left whole.
TEST(RunCli, FullDiskLeavesNothingNewAndTheEarlierRunWhole) {
    const fs::path out = fresh_dir("full_disk") / "out";
    ASSERT_EQ(run_cli({"run", "--lead-profile", kSmooth, "--duration", "2", "--out", out.string()}).exit_code, 0);
    const auto before = files_in(out);
    const std::string summary = read_file(out / "summary.csv"), manifest = read_file(out / "manifest.json");
    rlimit saved{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
    struct sigaction ignore {}, old_action {};
    ignore.sa_handler = SIG_IGN;
    sigaction(SIGXFSZ, &ignore, &old_action);
    rlimit small = saved;
    small.rlim_cur = 200 * 1024;  // the 200k tmpfs; a 60 s timeseries is about 1 MB
    setrlimit(RLIMIT_FSIZE, &small);
    const auto r = run_cli({"run", "--lead-profile", kSmooth, "--duration", "60", "--out", out.string()});
    setrlimit(RLIMIT_FSIZE, &saved);
    sigaction(SIGXFSZ, &old_action, nullptr);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << "the cause (errno text): " << r.err;
    EXPECT_EQ(r.err.find(".staging-"), std::string::npos) << "names a temporary: " << r.err;
    EXPECT_EQ(files_in(out), before);
    EXPECT_EQ(read_file(out / "summary.csv"), summary);
    EXPECT_EQ(read_file(out / "manifest.json"), manifest);
    for (const auto& e : fs::directory_iterator(out.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".staging-"), std::string::npos) << e.path() << " left behind";
}

// A rerun into a folder that holds an earlier run's outputs beside the user's own files (`--out .`
// in a scenario folder) swapped the whole folder out and deleted the user's files. Now only a
// folder holding nothing but outputs the new run replaces is swapped whole; any other is filled:
// the user's files and an earlier output the rerun does not write stay, the outputs are new.
TEST(RunCli, RerunIntoAFolderWithTheUsersFilesKeepsThem) {
    const fs::path out = fresh_dir("rerun_user_files");
    fs::create_directories(out / "scenario");
    write_text(out / "scenario" / "my.rou.xml", "<routes/>\n");
    write_text(out / "README", "my notes\n");
    for (int run = 0; run < 2; ++run) {
        const auto r = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration",
                                run == 0 ? "2" : "3", "--out", out.string()});
        ASSERT_EQ(r.exit_code, 0) << run << ": " << r.err;
        EXPECT_EQ(read_file(out / "README"), "my notes\n") << "after run " << run;
        EXPECT_EQ(read_file(out / "scenario" / "my.rou.xml"), "<routes/>\n") << "after run " << run;
    }
    EXPECT_NE(read_file(out / "manifest.json").find("\"duration_s\": 3"), std::string::npos) << "the second run's outputs";
    // A folder of outputs only is still replaced whole: an earlier extra output goes with it.
    const fs::path only = fresh_dir("rerun_outputs_only") / "out";  // its own parent: other tests stage beside theirs
    ASSERT_EQ(run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "2", "--out", only.string()})
                  .exit_code,
              0);
    const auto before = files_in(only);
    ASSERT_EQ(run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "3", "--out", only.string()})
                  .exit_code,
              0);
    EXPECT_EQ(files_in(only), before);
    for (const auto& e : fs::directory_iterator(only.parent_path()))
        EXPECT_EQ(e.path().filename().string().find(".staging-"), std::string::npos) << e.path() << " left behind";
}

// A break-it review: `--out s3` with the user's sumocfg in s3/network/ exited 0 and deleted it, and
// every other file there, when the run replaced network/ with its copies of the road. An input
// inside what the run replaces (network/, sumo/, its output files) is refused: exit 2, one line
// naming the option and the folder, the user's files untouched.
TEST(RunCli, InputsInsideWhatTheRunReplacesAreRefused) {
    const fs::path out = fresh_dir("inputs_in_out");
    fs::create_directories(out / "network");
    const fs::path scenario = fs::path(L2D_SOURCE_DIR) / "tests" / "bridge" / "sumo_game_highway";
    for (const auto& e : fs::directory_iterator(scenario)) fs::copy_file(e.path(), out / "network" / e.path().filename());
    const auto before = files_in(out);
    auto r = run_cli({"run", "--sumocfg", (out / "network" / "highway.sumocfg").string(), "--duration", "1", "--out",
                      out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--sumocfg: " + (out / "network" / "highway.sumocfg").string() +
                         " is inside --out's network/, which the run replaces whole"),
              std::string::npos) << r.err;
    EXPECT_EQ(files_in(out), before);
    // A scenario folder given as --out whose sumocfg names a net in network/ ("--out ." there).
    fs::copy_file(out / "network" / "highway.sumocfg", out / "top.sumocfg");
    std::string cfg = read_file(out / "top.sumocfg");
    for (const std::string name : {"highway.net.xml", "highway.rou.xml"})
        cfg.replace(cfg.find("\"" + name), name.size() + 1, "\"network/" + name);
    write_text(out / "top.sumocfg", cfg);
    r = run_cli({"run", "--sumocfg", (out / "top.sumocfg").string(), "--duration", "1", "--out", out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("a file of --sumocfg: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("is inside --out's network/"), std::string::npos) << r.err;
    // A rerun in place over the run's own copy of the road (network/ holds nothing else) is fine:
    // the files are copied back as they are (a review of the change: refused).
    const fs::path kept = fresh_dir("inputs_in_out_rerun");
    ASSERT_EQ(run_cli({"run", "--sumocfg", (scenario / "highway.sumocfg").string(), "--duration", "1", "--save-sumocfg",
                       "--no-timeseries", "--out", kept.string()}).exit_code, 0);
    r = run_cli({"run", "--sumocfg", (kept / "run.sumocfg").string(), "--duration", "1", "--no-timeseries", "--out", kept.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_regular_file(kept / "run.sumocfg")) << "without --save-sumocfg the rerun does not write it";
    // A user's additional file declaring an output, alone in OUT/network/ under its own name: the
    // run's copy would be rewritten (its output a bare file name), so it is no copy back as it is
    // (a break-it review: the first run exited 0 and replaced the user's file). Refused, untouched.
    const fs::path own = fresh_dir("inputs_in_out_additional");
    fs::create_directories(own / "network");
    for (const std::string name : {"highway.net.xml", "highway.rou.xml"}) fs::copy_file(scenario / name, own / name);
    const std::string detector = "<additional>\n  <e1Detector id=\"d1\" lane=\"" + std::string(kHighwayLane) +
                                 "\" pos=\"20\" freq=\"10\" file=\"../det/e1.xml\"/>\n</additional>\n";
    write_text(own / "network" / "add.xml", detector);
    cfg = read_file(scenario / "highway.sumocfg");
    cfg.replace(cfg.find("</input>"), 8, "<additional-files value=\"network/add.xml\"/></input>");
    write_text(own / "s.sumocfg", cfg);
    r = run_cli({"run", "--sumocfg", (own / "s.sumocfg").string(), "--duration", "1", "--out", own.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("add.xml is inside --out's network/"), std::string::npos) << r.err;
    EXPECT_EQ(read_file(own / "network" / "add.xml"), detector);
    // The run's own copy of it, rerun in place, comes back as it is.
    fs::create_directories(own / "det");
    fs::rename(own / "network" / "add.xml", own / "det" / "add.xml");
    cfg.replace(cfg.find("network/add.xml"), 15, "det/add.xml");
    write_text(own / "s.sumocfg", cfg);
    const fs::path again = own / "again";
    ASSERT_EQ(run_cli({"run", "--sumocfg", (own / "s.sumocfg").string(), "--duration", "1", "--save-sumocfg",
                       "--no-timeseries", "--out", again.string()}).exit_code, 0);
    const std::string kept_add = read_file(again / "network" / "add.xml");
    r = run_cli({"run", "--sumocfg", (again / "run.sumocfg").string(), "--duration", "1", "--no-timeseries", "--out", again.string()});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(read_file(again / "network" / "add.xml"), kept_add);
    // Another input, and an output file of the run: the CLI names the option.
    fs::copy_file(kSmooth, out / "summary.csv");
    r = run_cli({"run", "--engine", "euler", "--lead-profile", (out / "summary.csv").string(), "--duration", "1", "--out",
                 out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("--lead-profile: " + (out / "summary.csv").string() + " is inside --out's summary.csv, which "
                         "the run overwrites"),
              std::string::npos) << r.err;
    EXPECT_EQ(read_file(out / "summary.csv"), read_file(kSmooth));
    EXPECT_FALSE(fs::exists(out / "manifest.json"));
}

// Issue 13 F3: two runs on one --out shared a fixed temporary name and took no lock (one exited 0
// with the other's timeseries). Now --out is locked for the run: a second run exits 2, "busy".
TEST(RunCli, SecondRunOnALockedOutIsRefusedAsBusy) {
    const fs::path base = fresh_dir("busy_out");
    fs::create_directories(base);
    const fs::path out = base / "out";
    const int fd = ::open((base / ".out.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // this test plays the first run
    const auto r = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "2", "--out", out.string()});
    ::close(fd);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--out: " + out.string() + " is busy"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

// A break-it review: `--out lnk` with lnk -> real replaced the link by a folder (real stayed empty,
// the results on the wrong disk), and a run through the link to a busy folder was not refused.
// The link is followed: the outputs land in real, whose lock the run takes.
TEST(RunCli, AnOutThatIsASymbolicLinkIsWrittenThroughAndLockedAsItsTarget) {
    const fs::path base = fresh_dir("out_symlink");
    fs::create_directories(base / "real");
    fs::create_symlink("real", base / "lnk");
    auto r = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "2", "--out", (base / "lnk").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(base / "lnk"));
    EXPECT_TRUE(fs::is_regular_file(base / "real" / "manifest.json"));
    const int fd = ::open((base / ".real.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);  // this test plays a run writing real
    r = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "2", "--out", (base / "lnk").string()});
    ::close(fd);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("is busy"), std::string::npos) << r.err;
}

// A break-it review: options without effect ran without a word (--sumo-arg on the Euler engine;
// --sumo-binary without --gui, recorded in the manifest), and --write-sumo-sources with a user's
// sumocfg made DIR before it was refused. The latter two are exit 2, one line, nothing made; the
// first is said.
TEST(RunCli, OptionsWithoutEffectAreRefusedAndLeaveNothing) {
    const fs::path base = fresh_dir("no_effect");
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
        {{"run", "--lead-profile", kSmooth, "--sumo-binary", "sumo", "--out", (base / "o").string()}, "--sumo-binary: only with --gui"},
        {{"run", "--sumocfg", std::string(L2D_SOURCE_DIR) + "/tests/bridge/sumo_game_highway/highway.sumocfg",
          "--write-sumo-sources", (base / "src").string()},
         "nothing to write"}};
    for (const auto& [args, says] : cases) {
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << says << ": " << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(base / "o"));
    EXPECT_FALSE(fs::exists(base / "src"));
    // --sumo-arg on the Euler engine is said and the run goes on (a grid over both engines gives it
    // to both).
    const auto euler = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "2",
                                "--sumo-arg=--time-to-teleport=5", "--out", (base / "e").string()});
    EXPECT_EQ(euler.exit_code, 0) << euler.err;
    EXPECT_NE(euler.err.find("--sumo-arg: the Euler engine runs no SUMO; ignored"), std::string::npos) << euler.err;
}

// Issue 13 F21: a --gui whose SUMO exits at once ended after 60 s of libtraci retries with SIGPIPE
// (exit 141) and no message. Now the child's exit is noticed: exit 2, one line, within seconds.
// Issue 13 point 8: a bare word no option takes was dropped by Boost without a word, so a stray
// value ran with exit 0 ("run --phi 0.5 0.7" ran at 0.5; "run --save-sumocfg /dev/full" as if the
// flag took a path). Every command now refuses it: exit 2, one line, nothing written.
TEST(Cli, StrayArgumentIsRefusedByEveryCommand) {
    const fs::path dir = fresh_dir("stray_argument");
    for (const std::vector<std::string>& cmd :
         {std::vector<std::string>{"run", "--phi", "0.5", "0.7"}, {"run", "--save-sumocfg", "/dev/full"}, {"sweep", "stray"},
          {"validate", "stray"}, {"calibrate", "stray"}, {"reproduce", "stray"}, {"platoon-benchmark", "stray"},
          {"ring-benchmark", "stray"}, {"data", "lead-profile", "stray"}}) {
        std::vector<std::string> args = cmd;
        args.insert(args.end(), {"--out", (dir / "out").string()});
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << cmd[0] << ": " << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("unexpected argument '" + cmd.back() + "'"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out")) << cmd[0];
    }
}

TEST(RunCli, GuiWhoseSumoCannotStartFailsWithinSecondsWithOneLine) {
    const fs::path dir = fresh_dir("gui_fails");
    fs::create_directories(dir);
    write_text(dir / "fake-sumo-gui", "#!/bin/sh\necho 'FXApp::openDisplay: unable to open display :99' >&2\nexit 1\n");
    fs::permissions(dir / "fake-sumo-gui", fs::perms::owner_all);
    for (const std::string& binary : {(dir / "fake-sumo-gui").string(), std::string("/bin/false")}) {
        const auto started = std::chrono::steady_clock::now();
        const auto r = run_cli({"run", "--lead-profile", kSmooth, "--duration", "5", "--gui", "--sumo-binary", binary,
                                "--out", (dir / "out").string()});
        const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        EXPECT_EQ(r.exit_code, 2) << binary << ": " << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("--gui: " + binary + " exited with status 1 before accepting the TraCI connection"),
                  std::string::npos) << r.err;
        EXPECT_LT(took_s, 10.0) << binary;
        EXPECT_FALSE(fs::exists(dir / "out")) << "nothing written";
    }
}

// Issue 13 point 3: a SUMO started for --gui that runs but never opens its TraCI port (a script that
// sleeps) is given up after the documented 30 s bound, with one line, the program killed and nothing
// written (libtraci's own start retried for 60 s and then died of SIGPIPE, exit 141, without a word).
TEST(RunCli, GuiWhoseSumoNeverListensIsGivenUpAfterThirtySeconds) {
    const fs::path dir = fresh_dir("gui_never_listens");
    fs::create_directories(dir);
    const fs::path pid_file = dir / "sumo.pid";
    write_text(dir / "silent-sumo", "#!/bin/sh\necho $$ > '" + pid_file.string() + "'\nexec sleep 300\n");
    fs::permissions(dir / "silent-sumo", fs::perms::owner_all);
    const auto started = std::chrono::steady_clock::now();
    const auto r = run_cli({"run", "--lead-profile", kSmooth, "--duration", "5", "--gui", "--sumo-binary",
                            (dir / "silent-sumo").string(), "--out", (dir / "out").string()});
    const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(count_lines(r.err), 1) << r.err;
    EXPECT_NE(r.err.find("--gui: " + (dir / "silent-sumo").string() + " did not accept the TraCI connection within 30 s"),
              std::string::npos) << r.err;
    EXPECT_GE(took_s, 29.0);
    EXPECT_LT(took_s, 45.0);
    ASSERT_TRUE(fs::exists(pid_file));
    const pid_t sumo = static_cast<pid_t>(std::stol(read_file(pid_file)));
    EXPECT_NE(kill(sumo, 0), 0) << "the stand-in SUMO is still running";
    EXPECT_FALSE(fs::exists(dir / "out"));
}

// While --gui waits for a SUMO that runs but does not listen (here a script that sleeps), SIGINT
// ends the run at once (exit 130) and the program it started is killed, not left behind.
TEST(RunCli, GuiWaitingForItsSumoEndsCleanlyOnSigint) {
    const fs::path dir = fresh_dir("gui_wait_sigint");
    fs::create_directories(dir);
    const fs::path pid_file = dir / "sumo.pid";
    write_text(dir / "silent-sumo", "#!/bin/sh\necho $$ > '" + pid_file.string() + "'\nexec sleep 60\n");
    fs::permissions(dir / "silent-sumo", fs::perms::owner_all);
    test::Child child = test::start_cli({"run", "--lead-profile", kSmooth, "--duration", "5", "--gui", "--sumo-binary",
                                         (dir / "silent-sumo").string(), "--out", (dir / "out").string()},
                                        dir / "logs");
    for (int k = 0; k < 200 && !fs::exists(pid_file); ++k) usleep(50'000);
    ASSERT_TRUE(fs::exists(pid_file)) << "the stand-in SUMO did not start";
    usleep(200'000);
    const auto sent = std::chrono::steady_clock::now();
    ASSERT_EQ(kill(child.pid, SIGINT), 0);
    EXPECT_EQ(child.wait(), 130) << read_file(child.err);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count(), 3.0);
    const pid_t sumo = static_cast<pid_t>(std::stol(read_file(pid_file)));
    EXPECT_NE(kill(sumo, 0), 0) << "the stand-in SUMO is still running";
    EXPECT_FALSE(fs::exists(dir / "out"));
}

// Issue 13 F12: in a real run, an empty cell is a figure with no value (the lead has no leader,
// Euler has no fuel model, nobody arrived), and nothing finite is written as nan.
TEST(RunCli, EmptyCellsAreFiguresWithoutValue) {
    const fs::path out = fresh_dir("empty_cells");
    const auto r = run_cli({"run", "--engine", "euler", "--lead-profile", kSmooth, "--duration", "5", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string summary = read_file(out / "summary.csv");
    EXPECT_EQ(summary.find("nan"), std::string::npos) << summary;
    std::istringstream lines(summary);
    std::string header, v1;
    std::getline(lines, header);
    std::getline(lines, v1);
    // v1 (the lead): mean speed, std and energy have values; gap, headways, TTC, fuel and arrival none.
    EXPECT_EQ(v1.rfind("v1,lead,", 0), 0u) << v1;
    std::vector<std::string> cells;
    std::stringstream row(v1);
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    cells.resize(15);
    EXPECT_FALSE(cells[2].empty());
    for (int k : {5, 6, 7, 8, 9, 13}) EXPECT_EQ(cells[k], "") << "column " << k << " of " << v1;
    EXPECT_FALSE(cells[14].empty()) << "time_in_network_s";
    const std::string series = read_file(out / "timeseries.csv");
    EXPECT_EQ(series.find("nan"), std::string::npos);
    EXPECT_NE(series.find("\n0,v1,lead,"), std::string::npos);
}

// Bad input to validate (found by a break-it review): --engines was split by hand (an empty list
// ran nothing with exit 0, a bad name was blamed on "--engine"), and --out was made before the
// inputs were read, so every bad input left an empty folder.
TEST(ValidateCli, BadInputLeavesNoOutFolder) {
    const fs::path dir = fresh_dir("validate_bad_input");
    const fs::path out = dir / "out";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{"--engines", ""}, "--engines: empty list"},
        {{"--engines", "euler,carla"}, "--engines: 'carla' is not sumo or euler"},
        {{"--engines", "euler", "--file", (dir / "none.csv").string()}, "none.csv"},
        {{"--engines", "euler", "--idm-params", (dir / "none.csv").string()}, "none.csv"},
    };
    for (const auto& [extra, expected] : cases) {
        std::vector<std::string> args{"validate", "--out", out.string()};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = run_cli(args);
        EXPECT_EQ(r.exit_code, 2) << expected << ": " << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(expected), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out)) << expected;
    }
}

// A break-it review: a file with only a v9 row (or none for v4 and no '*' row) gave "calibrated"
// humans that were the default IDM, exit 0.
TEST(ValidateCli, ParameterRowsThatDoNotDriveThePlatoonAreRefused) {
    const fs::path dir = fresh_dir("validate_rows");
    fs::create_directories(dir);
    const std::string head = "vehicle,v0_mps,a_max_mps2,b_mps2,s0_m,tau_s,delta\n";
    write_text(dir / "v9.csv", head + "v9,30,1,1.5,2,1,4\n");
    write_text(dir / "no_v4.csv", head + "v3,30,1,1.5,2,1,4\nv5,30,1,1.5,2,1,4\n");
    for (const auto& [file, why] : std::vector<std::pair<std::string, std::string>>{
             {"v9.csv", "v9.csv: vehicle 'v9' is not in the 5-vehicle platoon"},
             {"no_v4.csv", "no_v4.csv: no row for v4 and no '*' row: it would drive as the default IDM"}}) {
        const auto r = run_cli({"validate", "--engines", "euler", "--idm-params", (dir / file).string()});
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    }
}

// Issue 13 F19 / point 5: validate's --out that cannot be a folder was an internal error (exit 1)
// after all its simulations had run; now exit 2 before them.
TEST(ValidateCli, OutThatCannotBeAFolderExitsTwoBeforeTheRuns) {
    const fs::path dir = fresh_dir("validate_bad_out");
    fs::create_directories(dir);
    write_text(dir / "a_file", "x\n");
    // Also a parent that does not exist: it was made (a break-it review: --out /nonexist/o made /nonexist).
    for (const auto& [out, why] : std::vector<std::pair<std::string, std::string>>{
             {"/dev/null", "/dev/null exists and is not a folder"},
             {(dir / "a_file" / "sub").string(), (dir / "a_file" / "sub").string() + ": the folder " +
                                                     (dir / "a_file").string() + " does not exist"},
             {(dir / "none" / "sub").string(), (dir / "none" / "sub").string() + ": the folder " +
                                                   (dir / "none").string() + " does not exist"}}) {
        const auto r = run_cli({"validate", "--engines", "euler", "--out", out});
        EXPECT_EQ(r.exit_code, 2) << r.err;
        EXPECT_EQ(count_lines(r.err), 1) << r.err;
        EXPECT_NE(r.err.find("--out: " + why), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "none"));
        EXPECT_EQ(r.out.find("Spacing RMSE"), std::string::npos) << "nothing ran";
    }
    {  // "DIR/" is DIR (its parent was taken to be DIR itself: "the folder DIR does not exist")
        const auto r = run_cli({"validate", "--engines", "euler", "--out", (dir / "made").string() + "/"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_TRUE(fs::exists(dir / "made" / "validation.md"));
    }
}

// Issue 3's validation: with the data's lead and second vehicle replayed, the calibrated humans
// reproduce the measured spacing better than default IDM humans, without collisions.
TEST(ValidateCli, CalibratedHumansTrackTheMeasuredSpacingBetterThanDefaultIdm) {
    const fs::path out = fresh_dir("validate");
    const auto r = run_cli({"validate", "--engines", "euler", "--out", out.string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // Progress, a line per run (issue 13 F23).
    EXPECT_NE(r.err.find("validate: 1/2 euler, calibrated: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("validate: 2/2 euler, default IDM: "), std::string::npos) << r.err;
    std::map<std::string, double> calibrated, defaults;
    std::istringstream csv(read_file(out / "validation.csv"));
    std::string line;
    std::getline(csv, line);
    while (std::getline(csv, line)) {
        std::vector<std::string> cells;
        std::stringstream row(line);
        for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
        ASSERT_EQ(cells.size(), 6u) << line;
        (cells[1] == "calibrated" ? calibrated : defaults)[cells[2]] = std::stod(cells[4]);
        EXPECT_EQ(cells[5], "0") << "collision in " << line;
    }
    ASSERT_EQ(calibrated.size(), 3u);
    for (const auto& [vehicle, rmse] : calibrated) {
        std::printf("%s: spacing RMSE calibrated %.2f m, default IDM %.2f m\n", vehicle.c_str(), rmse, defaults[vehicle]);
        EXPECT_LT(rmse, defaults[vehicle]) << vehicle;
        EXPECT_LT(rmse, 8.0) << vehicle;
    }
}

TEST(SumoScenarios, CommittedSourcesAreReproducible) {
    const fs::path root = fs::path(L2D_SOURCE_DIR) / "sumo_scenarios";
    const fs::path out = fresh_dir("scenario-sources");
    const std::string cmd = "bash " + (root / "generate.sh").string() + " " + L2D_CLI + " " + out.string() + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    int compared = 0;
    for (const auto& entry : fs::recursive_directory_iterator(out)) {
        if (!entry.is_regular_file()) continue;
        const fs::path committed = root / fs::relative(entry.path(), out);
        EXPECT_TRUE(fs::exists(committed)) << committed;
        EXPECT_EQ(read_file(entry.path()), read_file(committed)) << committed << " differs from what the code writes";
        ++compared;
    }
    EXPECT_EQ(compared, 19);  // platoon_5, platoon_10, ring_230, ring_260 (3 each), freeway (4), ring2 (3)
}

}  // namespace
}  // namespace l2d
