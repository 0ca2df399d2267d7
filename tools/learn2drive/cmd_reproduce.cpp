// `learn2drive reproduce`: the seed paper's experiment. Platoons of 5 and 8 vehicles with the AV
// at position 2, and of 10 vehicles with two AVs at positions 2 and 6, behind the shipped OpenACC
// lead profile with the calibrated human followers, for phi in {0, pi/4, pi/2}; plus the phi
// transition of the 5-vehicle platoon over phi = 0, pi/12, ..., pi/2. The points run as a sweep
// (parallel worker processes, resumable, DIR/points/ and DIR/results.csv), then:
//   DIR/tables/platoon_<n>.md and .csv  the per-vehicle tables with % change against phi = 0
//   DIR/tables.md                       all of them, with the set-up
//   DIR/plots/*.png (--plot-format)     tools/plot/l2d_plot.py reproduce (python3 + matplotlib)
// and the 5-vehicle tables are printed. Exit codes: 0 ok, 2 bad options, 1 failed points or plots,
// 128 + signal when interrupted by SIGINT, SIGTERM or SIGHUP (running points and the plotter are
// stopped, their work directories and the controller probe's temporary folder removed; finished
// points are kept, a rerun resumes).
#include "common/atomic_file.h"
#include "common/data_path.h"
#include "common/format.h"
#include "controller/registry.h"
#include "common/process.h"
#include "common/signals.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/options_text.h"
#include "tools/learn2drive/plot_tool.h"
#include "tools/learn2drive/run_check.h"
#include "tools/sweep/grid.h"
#include "tools/sweep/job_scripts.h"
#include "tools/sweep/merge.h"
#include "tools/sweep/paper_tables.h"
#include "tools/sweep/point_id.h"
#include "tools/sweep/process_pool.h"
#include "tools/sweep/sweep_runner.h"

#include <boost/program_options.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace l2d::cli {
namespace {

using namespace l2d::sweep;

const std::vector<std::string> kTablePhis = {"0", "pi/4", "pi/2"};
const std::vector<std::string> kTransitionPhis = {"0", "pi/12", "pi/6", "pi/4", "pi/3", "5*pi/12", "pi/2"};
const std::vector<int> kPlatoonSizes = {5, 8, 10};

/// AV positions per platoon size (1-based from the front; v1 is the replayed lead).
std::string av_positions(int vehicles) { return vehicles == 10 ? "2,6" : "2"; }

std::string first_existing(const std::vector<std::string>& candidates) {
    for (const auto& c : candidates)
        if (fs::exists(c)) return c;
    return "";
}

/// The AV controller when --controller is not given: lstm when it can be made here (registered,
/// its model loads), else linear_acc (said on stdout and in setup_note). Checked in this process: a
/// child's 1 s run did it before and left its folder in $TMPDIR when killed (a break-it review).
std::string default_controller(std::string& setup_note) {
    try {
        ControllerRegistry::instance().create("lstm", ControllerConfig{});
        return "lstm";
    } catch (const std::exception& e) {
        const std::string msg = std::string("controller lstm is not usable here (") + e.what() +
                                "); using linear_acc, which ignores phi (the phi columns then match)";
        std::cout << "reproduce: " << msg << '\n';
        setup_note += msg + ". ";
        return "linear_acc";
    }
}

/// The runs: every platoon size at the table phis, and the 5-vehicle platoon at the transition phis
/// (a point listed twice runs once).
std::vector<Point> reproduce_points(const std::string& engine, const std::string& controller, const std::string& lead,
                                    const std::string& idm, double duration_s) {
    auto make_point = [&](int vehicles, const std::string& phi) {
        Point p;
        p.settings = {{"scenario", "platoon"}, {"engine", engine}, {"controller", controller}, {"lead-profile", lead}};
        if (!idm.empty()) p.settings.push_back({"idm-params", idm});
        if (duration_s > 0) p.settings.push_back({"duration", format_number(duration_s, NumberStyle::unsigned_zero)});
        p.settings.push_back({"vehicles", std::to_string(vehicles)});
        p.settings.push_back({"av", av_positions(vehicles)});
        p.settings.push_back({"phi", phi});
        p.settings.push_back({"seed", "0"});
        return p;
    };
    std::vector<Point> points;
    std::set<std::string> ids;
    auto add = [&](const Point& p) {
        if (ids.insert(point_id(p)).second) points.push_back(p);
    };
    for (int n : kPlatoonSizes)
        for (const auto& phi : kTablePhis) add(make_point(n, phi));
    for (const auto& phi : kTransitionPhis) add(make_point(5, phi));
    return points;
}

/// tables/platoon_N.{md,csv} and tables.md from the merged results.csv; prints the 5-vehicle tables.
/// The plots of the earlier tables go first (`figures`, FigureFolder::remove_recorded).
void write_tables(const fs::path& out_dir, FigureFolder& figures, const std::string& lead, const std::string& idm,
                  const std::string& controller, const std::string& engine, double duration_s,
                  const std::string& setup_note) {
    figures.remove_recorded();
    const CsvTable merged = read_csv(out_dir / "results.csv");
    fs::create_directories(out_dir / "tables");
    std::string all = "# Learn2Drive reproduction: per-vehicle tables\n\n"
                      "Platoon behind the lead profile `" + fs::path(lead).filename().string() +
                      "`, humans " + (idm.empty() ? "default IDM" : "`" + fs::path(idm).filename().string() + "`") +
                      ", AV controller `" + controller + "`, engine `" + engine +
                      "`, seed 0, " +
                      (duration_s > 0 ? "the first " + format_number(duration_s) + " s of the profile (--duration)"
                                      : std::string("the whole profile")) +
                      ". AV positions (1-based from the lead v1): 5 and 8 vehicles: 2; 10 vehicles: 2 and 6. "
                      "Change columns: % against phi = 0.\n";
    if (!setup_note.empty()) all += "\nNote: " + setup_note + "\n";
    std::string five;
    for (int n : kPlatoonSizes) {
        const PaperTableQuery q{std::to_string(n), kTablePhis};
        const std::string md = paper_tables_markdown(merged, q);
        write_file_atomically(out_dir / "tables" / ("platoon_" + std::to_string(n) + ".md"), md);
        write_file_atomically(out_dir / "tables" / ("platoon_" + std::to_string(n) + ".csv"), paper_tables_csv(merged, q));
        all += "\n## " + std::to_string(n) + " vehicles (AV at " + av_positions(n) + ")\n\n" + md;
        if (n == 5) five = md;
    }
    write_file_atomically(out_dir / "tables.md", all);
    std::cout << "\n" << five;
    std::cout.flush();  // the tables before the plotter's output
}

/// The plots (tools/plot/l2d_plot.py reproduce) into out_dir/plots (`figures`: drawn into its
/// staging folder, committed when complete); kExitInternalError when the plotter fails.
int draw_plots(const fs::path& out_dir, FigureFolder& figures, const std::string& plot_format, const std::string& plot_dpi) {
    const std::vector<std::string> cmd =
        plot_command({"reproduce", "--dir", out_dir.string(), "--out", figures.stage().string(), "--final-dir",
                      figures.dir().string(), "--format", plot_format, "--dpi", plot_dpi});
    std::string line;  // the command that draws them again, into plots/ itself
    for (const auto& a : cmd)
        line += (line.empty() ? "" : " ") + shell_quote(a == figures.stage().string() ? figures.dir().string() : a);
    // As a pool child: an interrupt stops the plotter too (run_process would wait it out).
    throw_if_interrupted();
    ChildJob plot;
    plot.argv = cmd;
    const ChildResult pr = run_child(plot);
    throw_if_interrupted();
    const int rc = pr.signal ? 128 + pr.signal : pr.exit_code;
    if (rc != 0) {
        std::cerr << "learn2drive reproduce: plotting failed (" << line << "); the tables are written, "
                  << (out_dir / "plots").string() << " has none of the earlier run's plots\n";
        return kExitInternalError;
    }
    figures.commit();
    return kExitOk;
}

int reproduce_main(const std::vector<std::string>& args) {
    const InterruptScope interrupts;  // SIGINT/SIGTERM/SIGHUP: children stopped, temporaries removed, 128 + signal
    std::string out, engine, controller, progress_mode, plot_format, plot_dpi;
    int workers = 0;
    double duration_s = 0;
    po::options_description desc("learn2drive reproduce options");
    // clang-format off
    desc.add_options()
        ("help,h", "show this help")
        ("out", po::value(&out), "output directory (points/, results.csv, tables/, tables.md, plots/)")
        ("engine", po::value(&engine)->default_value("sumo"), "engine of every run: sumo | euler")
        ("controller", po::value(&controller)->default_value(""), "AV controller (default: lstm when it runs here, else linear_acc)")
        ("workers", po::value(&workers)->default_value(0), "worker processes (0 = core count)")
        ("duration", value_with_default(&duration_s, 0.0), "simulated time [s] per run (0 = the whole lead profile)")
        ("no-plots", "skip the plots")
        ("plot-format", po::value(&plot_format)->default_value("png"), "format of the plots: png | svg | pdf")
        ("plot-dpi", po::value(&plot_dpi)->default_value("150"), "resolution of the plots [dots per inch, 10-1200]")
        ("progress", po::value(&progress_mode)->default_value("auto"), "auto (bar on a terminal) | bar | lines");
    // clang-format on
    po::variables_map vm;
    if (!parse_subcommand_options(args, desc, "usage: learn2drive reproduce --out DIR [--engine sumo|euler] [--controller NAME]", vm)) return kExitOk;
    if (out.empty()) throw InputError("--out: required (the output directory)");
    if (engine != "sumo" && engine != "euler") throw InputError("--engine: expected sumo or euler, got '" + engine + "'");
    if (!vm["controller"].defaulted() && controller.empty()) throw InputError("--controller: empty name");
    if (workers < 0) throw InputError("--workers: must be >= 0");
    check_at_most(workers, kMaxWorkers, "--workers", "processes");
    if (!(duration_s >= 0)) throw InputError("--duration: must be >= 0");
    check_at_most(duration_s, kMaxDuration_s, "--duration", "s");
    check_plot_options(plot_format, plot_dpi, "--plot-format", "--plot-dpi");
    progress_bar(progress_mode, false);  // checked before anything runs
    const auto started = std::chrono::steady_clock::now();
    const std::string exe = self_executable();

    const std::string lead = first_existing({data_path("lead_profiles/openacc_part22_lead.csv"),
                                             data_path("lead_profiles/synthetic_smooth.csv")});
    if (lead.empty()) throw InputError("no lead profile found in " + data_path("lead_profiles/"));
    const std::string idm = first_existing({data_path("idm_params/openacc_part22.csv")});
    std::string setup_note;
    if (idm.empty()) setup_note += "calibrated IDM parameters not found: the followers use the default IDM set. ";
    if (controller.empty()) controller = default_controller(setup_note);
    const std::vector<Point> points = reproduce_points(engine, controller, lead, idm, duration_s);
    // Every point's options as run checks them, before the first runs (issue 13 F24: an unknown
    // controller failed all 13 points; a break-it review: --duration 500, beyond the lead profile).
    check_points(points, out);
    std::cout << "reproduce: controller " << controller << ", engine " << engine << ", lead profile " << lead
              << ", humans " << (idm.empty() ? "default IDM" : idm) << '\n';
    const std::vector<std::string> names = setting_names(points);

    const fs::path out_dir = out;
    {
        SweepSettings settings;
        settings.out_dir = out_dir;
        settings.learn2drive = exe;
        settings.workers = workers ? workers : default_workers();
        settings.progress = &std::cerr;
        settings.progress_bar = progress_bar(progress_mode, isatty(STDERR_FILENO));
        const SweepReport r = run_points(points, all_indices(points.size()), settings);
        for (const auto& f : r.failures) std::cerr << "learn2drive reproduce: " << f << '\n';
        if (r.interrupted_by) {
            std::cerr << "learn2drive reproduce: interrupted by " << signal_name(r.interrupted_by)
                      << "; finished points are kept, rerun to resume\n";
            return 128 + r.interrupted_by;
        }
        throw_if_interrupted();
        merge_results(points, names, out_dir);
        if (r.failed) return kExitInternalError;

        FigureFolder figures(out_dir / "plots");
        write_tables(out_dir, figures, lead, idm, controller, engine, duration_s, setup_note);
        int status = kExitOk;
        if (!vm.count("no-plots")) status = draw_plots(out_dir, figures, plot_format, plot_dpi);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        const std::string buf = format_fixed(wall, 1);
        std::cout << "reproduce: " << points.size() << " runs (" << r.finished << " run now, " << r.skipped
                  << " reused) in " << buf << " s wall with " << settings.workers << " workers; tables in "
                  << (out_dir / "tables.md").string() << (vm.count("no-plots") ? "" : ", plots in " + (out_dir / "plots").string())
                  << '\n';
        return status;
    }
}

const CommandRegistrar registrar("reproduce", "the seed paper's experiment: tables (Markdown, CSV) and plots", reproduce_main);

}  // namespace
}  // namespace l2d::cli
