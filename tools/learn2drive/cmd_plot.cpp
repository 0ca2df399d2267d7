// `learn2drive plot RUN_DIR...`: speed and gap profiles and time-space diagrams of any runs'
// output directories (timeseries.csv and/or timespace.csv), drawn by the project's plotting tool
// (tools/plot/l2d_plot.py runs, found by plot_tool.h), which checks the inputs and the options.
// Exit codes: 0 ok, 2 bad input (one line naming the file or option), 1 the tool failed.
#include "common/error.h"
#include "common/process.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/plot_tool.h"

#include <boost/program_options.hpp>

#include <iostream>

namespace po = boost::program_options;

namespace l2d::cli {
namespace {

// Forwarded to l2d_plot.py runs as given (it validates them), so one set of rules holds for both.
const char* const kForwarded[] = {"out", "profiles", "time-space", "format", "dpi", "vmin", "vmax", "labels", "every"};

int plot_main(const std::vector<std::string>& args) {
    std::vector<std::string> run_dirs;
    po::options_description desc("learn2drive plot options");
    // clang-format off
    desc.add_options()
        ("help,h", "show this help")
        ("out", po::value<std::string>(), "directory for profiles.<format> and timespace.<format>")
        ("profiles", po::value<std::string>(), "file of the speed and gap profiles instead (.png, .svg or .pdf)")
        ("time-space", po::value<std::string>(), "file of the time-space diagrams instead (.png, .svg or .pdf)")
        ("format", po::value<std::string>()->default_value("png"), "png | svg | pdf, where no file extension gives it")
        ("dpi", po::value<std::string>()->default_value("150"), "resolution [dots per inch, 10-1200]")
        ("vmin", po::value<std::string>()->default_value("0"), "speed at the bottom of the time-space colour scale [m/s]")
        ("vmax", po::value<std::string>(), "speed at its top [m/s] (default: the top speed over every run given)")
        ("labels", po::value<std::string>(), "panel titles, comma separated, one per RUN_DIR (default: the directory names)")
        ("every", po::value<std::string>(), "time-space sampling of a timeseries.csv [s] (default: 1, or a 300th of a run "
                                            "shorter than 300 s; a timespace.csv is drawn as written)")
        ("run-dir", po::value(&run_dirs), "run output directory (positional, one or more)");
    // clang-format on
    po::positional_options_description positional;
    positional.add("run-dir", -1);
    po::variables_map vm;
    po::store(po::command_line_parser(std::vector<std::string>(args.begin() + 1, args.end()))
                  .options(desc)
                  .positional(positional)
                  .run(),
              vm);
    if (vm.count("help")) {
        std::cout << "usage: learn2drive plot RUN_DIR [RUN_DIR...] (--out DIR | --profiles FILE | --time-space FILE) [options]\n"
                     "Speed and gap profiles (one column per run) and time-space diagrams (position against time\n"
                     "coloured by speed, one colour scale for every run given, one panel per lane where the\n"
                     "outputs have a lane column); every AV in its own colour.\n\n"
                  << desc << '\n';
        return kExitOk;
    }
    po::notify(vm);
    if (run_dirs.empty()) throw InputError("no run directory given (learn2drive plot RUN_DIR... --out DIR)");
    // The tool drew only the named file then, and --out was ignored (a break-it review).
    if (vm.count("out") && (vm.count("profiles") || vm.count("time-space")))
        throw InputError(std::string("--out and ") + (vm.count("profiles") ? "--profiles" : "--time-space") +
                         " exclude each other (--out DIR draws both, into DIR)");

    std::vector<std::string> tool{"--prog", "learn2drive plot", "runs"};
    tool.insert(tool.end(), run_dirs.begin(), run_dirs.end());
    for (const char* name : kForwarded) {
        // A defaulted --format would contradict a --profiles x.svg; the tool has the same default.
        const bool defaulted_format = std::string(name) == "format" && vm["format"].defaulted();
        if (vm.count(name) && !defaulted_format) tool.insert(tool.end(), {std::string("--") + name, vm[name].as<std::string>()});
    }
    const int rc = run_process({plot_command(tool)});
    if (rc == kExitOk || rc == kExitBadInput) return rc;  // the tool printed its one line
    std::cerr << "learn2drive plot: the plotting tool failed (exit " << rc << ")\n";
    return kExitInternalError;
}

const CommandRegistrar registrar("plot", "speed and gap profiles and time-space diagrams of run output directories",
                                 plot_main);

}  // namespace
}  // namespace l2d::cli
