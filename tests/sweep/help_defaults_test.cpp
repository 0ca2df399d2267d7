// Every command's --help prints its defaults as written: no floating-point default in Boost's
// 17-digit form (0.90000000000000002 for 0.9). Commands come from `learn2drive --help`, the data
// actions from `learn2drive data --help`; l2d-train too where it is built, and its refusals of bad
// options and missing default files.
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <sstream>

namespace l2d {
namespace {
using test::run_cli;

/// Names listed under "<heading>:" in a usage text, one per line as "  name  summary".
std::vector<std::string> listed_names(const std::string& usage, const std::string& heading) {
    std::vector<std::string> out;
    std::istringstream in(usage);
    bool inside = false;
    static const std::regex entry(R"(^  ([a-z][a-z0-9-]*)  )");
    std::smatch m;
    for (std::string line; std::getline(in, line);) {
        if (line == heading + ":") inside = true;
        else if (inside && std::regex_search(line, m, entry)) out.push_back(m[1]);
    }
    return out;
}

/// Lines of `help` with a number of ten or more decimals, e.g. "(=0.69999999999999996)".
std::string long_numbers(const std::string& help) {
    static const std::regex long_decimal(R"([0-9]\.[0-9]{10,})");
    std::string bad;
    std::istringstream in(help);
    for (std::string line; std::getline(in, line);)
        if (std::regex_search(line, long_decimal)) bad += line + "\n";
    return bad;
}

TEST(HelpDefaults, EveryCommandPrintsDefaultsAsWritten) {
    const auto top = run_cli({"--help"});
    ASSERT_EQ(top.exit_code, 0);
    const std::vector<std::string> commands = listed_names(top.out, "commands");
    ASSERT_GE(commands.size(), 9u) << top.out;
    std::vector<std::vector<std::string>> invocations;
    for (const auto& c : commands) invocations.push_back({c, "--help"});
    const auto data = run_cli({"data", "--help"});
    const std::vector<std::string> actions = listed_names(data.out + data.err, "actions");
    ASSERT_GE(actions.size(), 2u) << data.out << data.err;
    for (const auto& a : actions) invocations.push_back({"data", a, "--help"});
    int checked = 0;
    for (const auto& args : invocations) {
        const auto r = run_cli(args);
        const std::string label = args[0] + (args.size() > 2 ? " " + args[1] : "");
        EXPECT_EQ(r.exit_code, 0) << label << ": " << r.err;
        if (r.out.find("(=") == std::string::npos) continue;  // no defaults shown
        ++checked;
        EXPECT_EQ(long_numbers(r.out), "") << "learn2drive " << label << " --help";
    }
    EXPECT_GE(checked, 8) << "commands whose --help shows defaults";
}

/// Every "--help" of learn2drive: the commands and the data actions.
std::vector<std::vector<std::string>> every_help() {
    std::vector<std::vector<std::string>> invocations;
    for (const auto& c : listed_names(run_cli({"--help"}).out, "commands")) invocations.push_back({c, "--help"});
    const auto data = run_cli({"data", "--help"});
    for (const auto& a : listed_names(data.out + data.err, "actions")) invocations.push_back({"data", a, "--help"});
    return invocations;
}

// A default input file a help shows is the path it resolves to, which opens as written: run's
// `--lead-profile (=data/lead_profiles/...)` was a source-tree spelling, refused ("cannot open")
// when a user passed it from anywhere but the checkout's root (a documentation-truth review).
TEST(HelpDefaults, EveryDefaultInputFileShownOpensAsWritten) {
    static const std::regex file_default(R"(\(=([^)\s]+\.(csv|l2dm|txt|json)(,[^)\s]+)*)\))");
    int checked = 0;
    for (const auto& args : every_help()) {
        const auto r = run_cli(args);
        for (std::sregex_iterator m(r.out.begin(), r.out.end(), file_default), end; m != end; ++m) {
            std::istringstream items((*m)[1].str());
            for (std::string path; std::getline(items, path, ',');) {
                ++checked;
                EXPECT_TRUE(std::filesystem::is_regular_file(path))
                    << "learn2drive " << args[0] << " --help shows a default file that does not open: " << path;
            }
        }
        for (const char* relative : {"(=data/", " data/"})
            EXPECT_EQ(r.out.find(relative), std::string::npos)
                << "learn2drive " << args[0] << " --help names a source-tree relative path: " << r.out;
    }
    EXPECT_GE(checked, 4) << "run --lead-profile, platoon-benchmark --idm-params, validate --file and --idm-params";
}

TEST(HelpDefaults, TrainerPrintsDefaultsAsWritten) {
    const std::filesystem::path trainer = L2D_BINARY_DIR "/tools/train/l2d-train";
    if (!std::filesystem::exists(trainer)) GTEST_SKIP() << "l2d-train is not built here (no libtorch)";
    const std::string log = std::filesystem::current_path() / "l2d-train-help.txt";
    ASSERT_EQ(std::system(("'" + trainer.string() + "' --help > '" + log + "' 2>&1").c_str()), 0);
    const std::string help = test::read_file(log);
    EXPECT_NE(help.find("(="), std::string::npos) << help;
    EXPECT_EQ(long_numbers(help), "");
}

// l2d-train's default paths are relative to the working directory (no build path compiled in):
// started in an empty directory it stops with exit 2 naming the missing default file and writes
// nothing; --seed-workers without --seeds is refused the same way.
TEST(HelpDefaults, TrainerDefaultsAreRelativeAndBadOptionsExitTwo) {
    const std::filesystem::path trainer = L2D_BINARY_DIR "/tools/train/l2d-train";
    if (!std::filesystem::exists(trainer)) GTEST_SKIP() << "l2d-train is not built here (no libtorch)";
    const std::filesystem::path dir = test::fresh_dir("trainer-empty");
    std::filesystem::create_directories(dir);
    const std::string log = (std::filesystem::current_path() / "l2d-train-bad.txt").string();
    const auto run = [&](const std::string& args) {
        const int status = std::system(("cd '" + dir.string() + "' && '" + trainer.string() + "' " + args + " > '" + log +
                                        "' 2>&1")
                                           .c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    EXPECT_EQ(run("--seed-workers 2"), 2);
    EXPECT_NE(test::read_file(log).find("--seed-workers needs --seeds"), std::string::npos) << test::read_file(log);
    EXPECT_EQ(run("--epochs 1"), 2);
    const std::string err = test::read_file(log);
    EXPECT_NE(err.find("data/"), std::string::npos) << "names the default file it looked for: " << err;
    EXPECT_EQ(err.find(L2D_SOURCE_DIR), std::string::npos) << "no source-tree path: " << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line: " << err;
    EXPECT_TRUE(test::files_in(dir).empty()) << "nothing written";
}

}  // namespace
}  // namespace l2d
