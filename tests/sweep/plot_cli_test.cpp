// learn2drive plot on small runs' outputs: each format (PNG, SVG, PDF; by --format and by the file
// extension) gives a valid file (PNG signature, well-formed SVG, PDF header and trailer; then
// l2d_plot.py check); each AV of a two-AV platoon has its own colour; a lane column gives one
// time-space panel per lane; bad input exits 2 with one line naming the file or option.
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace l2d {
namespace {
namespace fs = std::filesystem;
using test::fresh_dir;
using test::read_file;
using test::run_cli;

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

std::size_t count_of(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

/// What is wrong with `path` as a file of its extension, or "" (the header bytes only).
std::string format_problem(const fs::path& path) {
    if (!fs::is_regular_file(path)) return "missing";
    const std::string data = read_file(path);
    const std::string ext = path.extension().string();
    if (ext == ".png" && data.rfind("\x89PNG\r\n\x1a\n", 0) != 0) return "no PNG signature";
    if (ext == ".svg" && (data.rfind("<?xml", 0) != 0 || data.find("<svg") == std::string::npos ||
                          data.find("</svg>") == std::string::npos))
        return "not an SVG document";
    if (ext == ".pdf" && (data.rfind("%PDF-", 0) != 0 || data.find("%%EOF", data.size() - std::min<std::size_t>(data.size(), 64)) ==
                                                             std::string::npos))
        return "no PDF header or trailer";
    return "";
}

class PlotCli : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        if (!test::have_matplotlib()) return;
        // Per process: ctest runs every TEST of this suite as its own process, possibly at once; a
        // shared folder was wiped by one process's set-up while another wrote into it.
        root_ = new fs::path(fresh_dir("plot-cli-" + std::to_string(::getpid())));
        // The small run (SUMO, 5 vehicles, AV at v2), and a 10-vehicle Euler platoon with
        // two AVs that also writes timespace.csv.
        const auto a = run_cli({"run", "--duration", "5", "--out", (*root_ / "p5").string()});
        ASSERT_EQ(a.exit_code, 0) << a.err;
        const auto b = run_cli({"run", "--engine", "euler", "--vehicles", "10", "--av", "2,6", "--duration", "20",
                                "--timespace-every", "0.5", "--out", (*root_ / "p10").string()});
        ASSERT_EQ(b.exit_code, 0) << b.err;
    }
    void SetUp() override {
        if (!test::have_matplotlib())
            GTEST_SKIP() << "/usr/bin/python3 has no matplotlib (tools/install-deps.sh installs python3-matplotlib)";
    }
    static fs::path run(const char* name) { return *root_ / name; }
    static fs::path* root_;
};
fs::path* PlotCli::root_ = nullptr;

TEST_F(PlotCli, EachFormatByOptionGivesValidFiles) {
    for (const std::string fmt : {"png", "svg", "pdf"}) {
        const fs::path out = run("by-format") / fmt;
        const auto r = run_cli({"plot", run("p5").string(), run("p10").string(), "--out", out.string(), "--format", fmt,
                                "--dpi", "72"});
        ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
        std::string files;
        for (const char* kind : {"profiles", "timespace"}) {
            const fs::path p = out / (std::string(kind) + "." + fmt);
            EXPECT_EQ(format_problem(p), "") << p;
            files += " '" + p.string() + "'";
        }
        const std::string check = "/usr/bin/python3 '" L2D_SOURCE_DIR "/tools/plot/l2d_plot.py' check --min-kb 5" + files +
                                  " > '" + (out / "check.log").string() + "' 2>&1";
        EXPECT_EQ(std::system(check.c_str()), 0) << read_file(out / "check.log");
    }
}

TEST_F(PlotCli, FileExtensionsChooseTheFormat) {
    const fs::path out = run("by-extension");
    fs::create_directories(out);  // --profiles / --time-space name files in a folder that exists
    const auto r = run_cli({"plot", run("p10").string(), "--profiles", (out / "speed_gap.svg").string(), "--time-space",
                            (out / "ts.pdf").string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(format_problem(out / "speed_gap.svg"), "");
    EXPECT_EQ(format_problem(out / "ts.pdf"), "");
    EXPECT_FALSE(fs::exists(out / "timespace.png")) << "only the files asked for";
    // A plot has the mode of any new file, 0666 less the umask (a break-it review: mkstemp's 0600).
    const mode_t mask = ::umask(0);
    ::umask(mask);
    struct stat st {};
    ASSERT_EQ(::stat((out / "ts.pdf").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0666 & ~mask);
    const auto png = run_cli({"plot", run("p5").string(), "--profiles", (out / "p.png").string(), "--dpi", "200"});
    ASSERT_EQ(png.exit_code, 0) << png.err;
    EXPECT_EQ(format_problem(out / "p.png"), "");
}

TEST_F(PlotCli, EveryAvHasItsOwnColour) {
    const fs::path out = run("colours");
    ASSERT_EQ(run_cli({"plot", run("p10").string(), "--out", out.string(), "--format", "svg"}).exit_code, 0);
    const std::string svg = read_file(out / "profiles.svg");
    // AV_COLOURS of l2d_plot.py: v2 the first, v6 the second.
    EXPECT_NE(svg.find("#d62728"), std::string::npos) << "v2's colour";
    EXPECT_NE(svg.find("#ff7f0e"), std::string::npos) << "v6's colour";
    const std::string ts = read_file(out / "timespace.svg");
    EXPECT_NE(ts.find("#d62728"), std::string::npos);
    EXPECT_NE(ts.find("#ff7f0e"), std::string::npos);
}

TEST_F(PlotCli, LaneColumnGivesOnePanelPerLane) {
    // p10's timeseries with a lane column: v1-v5 in lane 0, v6-v10 in lane 1.
    const fs::path lanes = run("two-lanes");
    fs::create_directories(lanes);
    std::ifstream in(run("p10") / "timeseries.csv");
    std::ofstream outcsv(lanes / "timeseries.csv");
    std::string line;
    std::getline(in, line);
    outcsv << line << ",lane\n";
    while (std::getline(in, line)) {
        const std::size_t a = line.find(','), b = line.find(',', a + 1);
        const int vehicle = std::stoi(line.substr(a + 2, b - a - 2));
        outcsv << line << ',' << (vehicle <= 5 ? 0 : 1) << '\n';
    }
    outcsv.close();
    const fs::path out = run("lane-plots");
    fs::create_directories(out);  // --time-space names a file in a folder that exists
    ASSERT_EQ(run_cli({"plot", lanes.string(), "--time-space", (out / "lanes.svg").string()}).exit_code, 0);
    ASSERT_EQ(run_cli({"plot", run("p10").string(), "--time-space", (out / "one.svg").string()}).exit_code, 0);
    // matplotlib names each axes group axes_N in the SVG; the colour bar is one more.
    EXPECT_EQ(count_of(read_file(out / "one.svg"), "<g id=\"axes_"), 2u);
    EXPECT_EQ(count_of(read_file(out / "lanes.svg"), "<g id=\"axes_"), 3u);
}

TEST_F(PlotCli, BadInputExitsTwoWithOneLineNamingIt) {
    const fs::path empty = run("empty-run");
    fs::create_directories(empty);
    const std::string out = run("bad-out").string();
    // A break-it review: a timeseries.csv cut in the middle of a row was a Python traceback, exit 1.
    const fs::path cut = run("cut-run");
    fs::create_directories(cut);
    const std::string whole = read_file(run("p5") / "timeseries.csv");
    test::write_text(cut / "timeseries.csv", whole.substr(0, whole.find('\n', whole.size() / 2) + 20));
    struct Case {
        std::vector<std::string> args;
        std::string named;
    };
    const std::vector<Case> cases = {
        {{"plot", run("no-such-run").string(), "--out", out}, "no-such-run"},
        {{"plot", empty.string(), "--out", out}, "no timeseries.csv"},
        {{"plot", run("p5").string(), "--out", out, "--dpi", "abc"}, "--dpi"},
        {{"plot", run("p5").string(), "--out", out, "--dpi", "0"}, "--dpi"},
        {{"plot", run("p5").string(), "--out", out, "--format", "gif"}, "--format"},
        {{"plot", run("p5").string(), "--profiles", out + "/x.gif"}, "x.gif"},
        {{"plot", run("p5").string(), "--profiles", out + "/x.png", "--format", "svg"}, "--format"},
        {{"plot", run("p5").string()}, "--out"},
        {{"plot", "--out", out}, "run directory"},
        // Issue 13 point 5: plot files are regular files, never a device, and not both the same.
        {{"plot", run("p5").string(), "--profiles", "/dev/full"}, "--profiles: /dev/full exists and is not a regular file"},
        // A break-it review: a file outside --out made the folders of its path (README: it must exist).
        {{"plot", run("p5").string(), "--time-space", out + "/sub/ts.svg"}, "--time-space: " + out + "/sub/ts.svg: the folder " + out + "/sub does not exist"},
        {{"plot", run("p5").string(), "--time-space", "/dev/null", "--format", "png"}, "--time-space: /dev/null exists"},
        {{"plot", run("p5").string(), "--profiles", empty.string()}, "--profiles: " + empty.string() + " exists and is not a regular file"},
        {{"plot", run("p5").string(), "--profiles", out + "/same.png", "--time-space", out + "/same.png"},
         "--time-space: " + out + "/same.png is also --profiles"},
        // The colour scale and sampling are checked before any figure: profiles.png was written
        // before a --vmax below --vmin was noticed, and NaN / inf were taken.
        {{"plot", run("p5").string(), "--out", out, "--vmin", "10", "--vmax", "5"}, "--vmax: 5 is not above --vmin 10"},
        {{"plot", run("p5").string(), "--out", out, "--vmin", "nan"}, "--vmin: nan is not a finite number"},
        {{"plot", run("p5").string(), "--out", out, "--vmax", "inf"}, "--vmax: inf is not a finite number"},
        {{"plot", run("p5").string(), "--out", out, "--every", "nan"}, "--every: nan is not a finite number above 0"},
        {{"plot", cut.string(), "--out", out}, "timeseries.csv:"},
        {{"plot", run("p5").string(), "--out", out, "--profiles", out + "/x.png"}, "--out and --profiles exclude each other"},
    };
    for (const auto& c : cases) {
        const auto r = run_cli(c.args);
        std::string cmd;
        for (const auto& a : c.args) cmd += a + " ";
        EXPECT_EQ(r.exit_code, 2) << cmd << r.err;
        EXPECT_EQ(lines_of(r.err).size(), 1u) << cmd << r.err;
        EXPECT_NE(r.err.find(c.named), std::string::npos) << cmd << r.err;
        EXPECT_EQ(r.err.rfind("learn2drive plot: ", 0), 0u) << r.err;
    }
    EXPECT_FALSE(fs::exists(out)) << "nothing written on bad input";
}

// Without a data folder (a copy of the program and its libraries alone, away from any build tree or
// prefix) `plot` exited 1, an internal error, naming ".../l2d_plot.py" without its plot/ folder
// (a documentation-truth review). It is a missing installation, reported as `run` reports its
// missing data: exit 2, one line naming the place looked in.
TEST(PlotCliNoData, AMissingPlottingToolExitsTwoNamingItsPlace) {
    char tmpl[] = "/tmp/l2d-nodata-XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    const fs::path bin = tmpl;
    fs::copy_file(L2D_CLI, bin / "learn2drive");
    fs::permissions(bin / "learn2drive", fs::perms::owner_all);
    for (const char* lib : {"common", "controller", "bridge"})
        for (const auto& e : fs::directory_iterator(fs::path(L2D_BINARY_DIR) / lib))
            if (e.path().filename().string().rfind("libl2d_", 0) == 0 && e.path().string().find(".so") != std::string::npos)
                fs::copy_file(e.path(), bin / e.path().filename());  // the link's target's bytes
    const auto run = [&](const std::string& args) {
        const std::string cmd = "cd '" + bin.string() + "' && env -u L2D_DATA_DIR -u L2D_PLOT_SCRIPT LD_LIBRARY_PATH='" +
                                bin.string() + "' ./learn2drive " + args + " > out.txt 2> err.txt";
        const int status = std::system(cmd.c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    EXPECT_EQ(run("run --engine euler --duration 1 --out run-out"), 2) << read_file(bin / "err.txt");
    EXPECT_NE(read_file(bin / "err.txt").find("<learn2drive data not found: set L2D_DATA_DIR>/lead_profiles/"),
              std::string::npos)
        << read_file(bin / "err.txt");
    fs::create_directories(bin / "a-run");
    EXPECT_EQ(run("plot a-run --out figures"), 2) << read_file(bin / "err.txt");
    const std::string err = read_file(bin / "err.txt");
    EXPECT_NE(err.find("the plotting tool is missing: <learn2drive data not found: set L2D_DATA_DIR>/plot/l2d_plot.py"),
              std::string::npos)
        << err;
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_FALSE(fs::exists(bin / "figures"));
    fs::remove_all(bin);
}

}  // namespace
}  // namespace l2d
