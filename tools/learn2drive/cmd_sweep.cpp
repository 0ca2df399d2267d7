// `learn2drive sweep`: many `learn2drive run`s over the Cartesian product of a grid file
// (format in tools/sweep/grid.h), run by N worker processes, resumable, merged into
// DIR/results.csv; or, beyond one machine, a Slurm job array / GNU parallel script whose tasks
// run one point each (--point) and a final --merge (job scripts: tools/sweep/job_scripts.h).
// Exit codes: 0 all points finished (and merged), 2 bad grid or options (also when every point
// that failed was refused by run as bad input, exit 2: a grid value run rejects), 1 some points
// failed otherwise or are missing or fail their check (finished ones are kept and merged), 128 + signal when
// interrupted by SIGINT, SIGTERM or SIGHUP (finished points kept, work directories removed).
#include "bridge/run.h"
#include "common/angle.h"
#include "common/atomic_file.h"
#include "common/checksum.h"
#include "common/format.h"
#include "common/input_file.h"
#include "common/process.h"
#include "common/signals.h"
#include "controller/checks.h"
#include "controller/registry.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/controller_params.h"
#include "tools/learn2drive/options_text.h"
#include "tools/learn2drive/run_check.h"
#include "tools/sweep/grid.h"
#include "tools/sweep/job_scripts.h"
#include "tools/sweep/merge.h"
#include "tools/sweep/point_id.h"
#include "tools/sweep/shared_runs.h"
#include "tools/sweep/sweep_runner.h"

#include <boost/program_options.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <regex>
#include <set>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace l2d::cli {
namespace {

using namespace l2d::sweep;

// Where the sweep guide is: not installed with the data, but as documentation (tools/cmake/install.cmake).
const std::string kSweepGuide =
    "tools/sweep/README.md in a source checkout, PREFIX/share/doc/learn2drive/sweep/README.md in an install";

/// The long option names of `learn2drive run`, read from its --help (so the grid check follows
/// run's options without a second list to maintain).
std::set<std::string> run_option_names(const std::string& exe) {
    std::set<std::string> names;
    const std::string text = capture_output({exe, "run", "--help"});
    static const std::regex option_line(R"(^  (?:-\w \[ )?--([a-z0-9][a-z0-9-]*))");
    std::istringstream in(text);
    std::string line;
    std::smatch m;
    while (std::getline(in, line))
        if (std::regex_search(line, m, option_line)) names.insert(m[1].str());
    return names;
}

/// The controllers a point's run may take: its `controller`, or else the scenario's defaults
/// (bridge/run.h default_av_controllers).
std::vector<std::string> point_controllers(const Point& point) {
    if (const std::string* name = point.find("controller")) return {*name};
    return default_av_controllers();
}

/// Whether a point's run depends on its phi: one of its controllers reads phi. An unknown name
/// counts as reading it, and so does a phi run refuses (a review of the change: `phi = 0, 3`
/// linked the phi = 3 point to the phi = 0 run, exit 0, where `run --phi 3` exits 2): the point
/// runs, to fail with run's message.
bool point_reads_phi(const Point& point) {
    if (const std::string* phi = point.find("phi")) {
        try {
            svo_angle_within_tolerance(parse_angle(*phi), "phi");
        } catch (const InputError&) {
            return true;
        }
    }
    const ControllerRegistry& registry = ControllerRegistry::instance();
    const std::vector<std::string> names = point_controllers(point);
    return std::any_of(names.begin(), names.end(),
                       [&](const std::string& name) { return !registry.contains(name) || registry.reads_phi(name); });
}

/// The settings of a point that reach its run (sweep/shared_runs.h): all but a phi its controller
/// does not read and a controller-param scoped to another controller (controller_param_applies;
/// one run refuses is kept, so the point runs and fails with run's message).
std::vector<Setting> point_run_settings(const Point& point) {
    const bool reads_phi = point_reads_phi(point);
    const std::vector<std::string> names = point_controllers(point);
    // An unknown controller reads everything, as it reads phi: the point runs, to fail with run's
    // message (a review of the change: it was linked to another failing point's run).
    const ControllerRegistry& registry = ControllerRegistry::instance();
    const bool known = std::all_of(names.begin(), names.end(), [&](const std::string& name) { return registry.contains(name); });
    std::vector<Setting> out;
    for (const Setting& s : point.settings) {
        if (s.first == "phi" && !reads_phi) continue;
        if (s.first == "controller-param" && known &&
            std::none_of(names.begin(), names.end(), [&](const std::string& name) { return controller_param_applies(s.second, name); }))
            continue;
        out.push_back(s);
    }
    return out;
}

std::string seconds_text(double s) { return format_fixed(s, 1) + " s"; }

std::string absolute_text(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

/// The job scripts' own copy of the grid, DIR/grid-<FNV-1a 64 of its text>.txt: every task and the
/// merge job read the plan they were emitted for, whatever a later sweep or emit into DIR writes
/// as DIR/grid.txt (a break-it review: a local sweep of another plan rewrote grid.txt under a
/// queued array, whose tasks then ran that plan's points, and the merge left three finished points out).
fs::path plan_copy(const std::string& grid_text, const fs::path& out_dir) {
    return out_dir / ("grid-" + fnv1a64_hex(grid_text) + ".txt");
}

/// A folder that is no sweep folder yet (no points/ in it) keeps its own grid.txt and results.csv
/// (a break-it review: `--out .` in a folder of the user's replaced both): InputError naming it.
void refuse_foreign_files(const fs::path& out_dir, const std::string& grid_path) {
    std::error_code ec;
    if (fs::is_directory(out_dir / "points", ec)) return;
    for (const char* name : {"grid.txt", "results.csv"}) {
        const fs::path file = out_dir / name;
        if (!fs::exists(file, ec)) continue;
        if (name == std::string("grid.txt") && fs::equivalent(file, grid_path, ec)) continue;  // the grid itself
        throw InputError("--out: " + out_dir.string() + " is no sweep folder (no points/ in it) but holds " + file.string() +
                         ", which a sweep writes; choose another --out, or move the file");
    }
}

/// The modes (--point, --merge, --emit, --list) exclude each other, and each option belongs to its mode.
void check_mode_options(const po::variables_map& vm, const std::string& emit) {
    if ((vm.count("merge") ? 1 : 0) + (vm.count("point") ? 1 : 0) + (emit.empty() ? 0 : 1) + (vm.count("list") ? 1 : 0) > 1)
        throw InputError("--point, --merge, --emit and --list exclude each other");
    // Ignored before (a break-it review): a task runs its one point alone.
    if (vm.count("point") && vm.count("workers") && !vm["workers"].defaulted())
        throw InputError("--workers: not with --point (a task runs its one point)");
    for (const char* name : {"slurm-time", "slurm-mem", "slurm-partition", "slurm-account", "slurm-setup", "slurm-max-array", "slurm-throttle"})
        if (vm.count(name) && !vm[name].defaulted() && emit != "slurm")
            throw InputError(std::string("--") + name + ": only with --emit slurm");
    if (vm.count("binary") && emit.empty()) throw InputError("--binary: only with --emit slurm or parallel");
}

/// check_some_point_runs (run_check.h); for job scripts (`emitting`) its finding is a note: the
/// tasks run elsewhere, maybe on inputs an earlier job makes or with --binary's build (a review of
/// the change), and the scripts are written.
void check_a_point_runs(const std::vector<Point>& points, const std::string& grid_path, const fs::path& out_dir,
                        bool emitting) {
    try {
        check_some_point_runs(points, grid_path, out_dir);
    } catch (const InputError& e) {
        if (!emitting) throw;
        std::cerr << "learn2drive sweep: note: " << e.what() << "; emitting the scripts all the same\n";
    }
}

/// --emit slurm | parallel: the job scripts of a grid of `points` points into out_dir (binary "" = this
/// executable, exe; parallel_jobs 0 = GNU parallel's default).
int emit_job_scripts(const std::string& emit, const SlurmOptions& slurm, const std::string& binary, const std::string& exe,
                     const std::string& out, const std::string& grid_path, std::size_t points, int parallel_jobs) {
    const fs::path out_dir = out;
    JobScriptSpec spec;
    spec.learn2drive = binary.empty() ? exe : binary;
    spec.out_dir = absolute_text(out);
    // GNU parallel replaces {}, {.}, {/}, ... anywhere in its command, quoted or not (a break-it
    // review: --out "par/a{.}b" made every task read par/a3b/grid.txt). Refused before anything is written.
    if (emit == "parallel")
        for (const auto& [option, path] : {std::pair{"--out", spec.out_dir}, {"--binary", spec.learn2drive}})
            if (path.find_first_of("{}") != std::string::npos)
                throw InputError(std::string(option) + ": " + path + " has '{' or '}', which GNU parallel replaces in " +
                                 "its command; choose a path without them");
    const std::string grid_text = read_regular_file(grid_path, kMaxGridFileBytes, "grid file");
    spec.grid = absolute_text(plan_copy(grid_text, out_dir).string());  // written below
    spec.work_dir = fs::current_path().string();
    spec.points = points;
    spec.parallel_jobs = parallel_jobs;
    // The scripts first: one that cannot be written (slurm_scripts refuses an --out with '"') is
    // exit 2 with nothing in DIR (a break-it review found grid.txt, points/ and slurm/ there).
    const SlurmScripts scripts = emit == "slurm" ? slurm_scripts(spec, slurm) : SlurmScripts{};
    const std::string parallel = emit == "parallel" ? parallel_script(spec) : std::string();
    // As a local sweep says it (a break-it review: an --out that is a file, or DIR/slurm a file, was
    // "internal error: filesystem error", exit 1).
    for (const fs::path& dir : {out_dir, out_dir / "points", emit == "slurm" ? out_dir / "slurm" : out_dir}) {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw OutputError("--out: cannot create " + dir.string() + ": " + ec.message());
    }
    const FileLock lock = lock_sweep_dir(out_dir);  // not while a local sweep of DIR runs
    write_file_atomically(plan_copy(grid_text, out_dir), grid_text);
    if (fs::absolute(out_dir / "grid.txt").lexically_normal() != fs::absolute(grid_path).lexically_normal())
        write_file_atomically(out_dir / "grid.txt", grid_text);
    if (binary.empty() && fs::exists(fs::path(exe).parent_path().parent_path() / "learn2drive-data-dir"))
        std::cerr << "learn2drive sweep: note: the tasks will run " << exe << ", a build-tree binary; on a "
                  << "cluster deploy an installed portable build (" << kSweepGuide << ") and pass --binary\n";
    // Accepted (the nodes may have it where this machine has not), but said: a typo in it made every
    // task fail on the nodes with "No such file or directory".
    if (std::error_code ec; !binary.empty() && !fs::exists(binary, ec))
        std::cerr << "learn2drive sweep: note: --binary " << binary << " does not exist on this machine; "
                  << "the tasks fail unless the machines that run them have it there\n";
    if (emit == "slurm") {
        const std::vector<std::pair<std::string, const std::string*>> files = {
            {"sweep.slurm", &scripts.array}, {"sweep-merge.slurm", &scripts.merge}, {"sweep-submit.sh", &scripts.submit}};
        for (const auto& [name, text] : files) {
            write_file_atomically(out_dir / name, *text);
            chmod((out_dir / name).c_str(), 0755);
            std::cout << (out_dir / name).string() << '\n';
        }
        std::cout << "submit: sh " << shell_quote(spec.out_dir + "/sweep-submit.sh") << "   ("
                  << slurm_chunks(points, slurm.max_array).size()
                  << " job array(s), then the merge into results.csv)\n";
        return kExitOk;
    }
    const fs::path script = out_dir / "sweep-parallel.sh";
    write_file_atomically(script, parallel);
    chmod(script.c_str(), 0755);
    std::cout << script.string() << '\n' << "run: " << shell_quote(absolute_text(script.string())) << '\n';
    return kExitOk;
}

/// "merged 3 of 4 points into DIR/results.csv", what was kept of the earlier table, or that
/// nothing was written (a break-it review: the line named a results.csv that did not exist).
std::string merge_text(const MergeReport& r, std::size_t points, const fs::path& out_dir) {
    if (!r.written) return "no point finished, " + (out_dir / "results.csv").string() + " not written";
    std::string text = "merged " + std::to_string(r.merged) + " of " + std::to_string(points) + " points into " +
                       (out_dir / "results.csv").string();
    if (!r.kept_old.empty()) text += " (the earlier table, with rows or columns the new one has not, kept as " + r.kept_old.string() + ")";
    return text;
}

/// The points a merge left out because they fail their check, one line each on stderr.
void report_failed_checks(const MergeReport& r, const std::vector<Point>& points, const SharedRunSources& source) {
    for (const auto& [index, problem] : r.failed_check) {
        // A linked point's files are its shared run's (a review of the change: the file was named
        // as if it were the point's own).
        const std::string shared = index < source.size() && source[index]
                                       ? ", the files of point " + std::to_string(*source[index]) + " (" +
                                             point_id(points[*source[index]]) + ")'s run, which it shares"
                                       : "";
        std::cerr << "learn2drive sweep: point " << index << " (" << point_id(points[index]) << ") fails its check ("
                  << problem << shared << "): not merged; rerun the sweep to re-run it\n";
    }
}

/// --merge: the finished points into out_dir/results.csv; a missing or failing point is an internal error.
/// It takes DIR's lock, as a local sweep and --emit do (a break-it review: a --merge during a local
/// sweep of DIR wrote results.csv while that sweep committed points and wrote its own). The merge
/// job of --emit slurm and the end of --emit parallel's script run it when no local sweep holds
/// the lock (their --point tasks take none); a local sweep merges in its own process.
int merge_only(const std::vector<Point>& points, const Grid& grid, const fs::path& out_dir) {
    std::error_code ec;
    if (!fs::is_directory(out_dir / "points", ec))
        throw InputError("--out: " + out_dir.string() + " is not a sweep folder (no points/ in it) to --merge");
    const FileLock lock = lock_sweep_dir(out_dir);  // refused while a local sweep of DIR runs
    const SharedRunSources source = shared_runs(points, point_run_settings);
    const MergeReport r = merge_results(points, grid.names(), out_dir, source);
    std::cout << "sweep: " << merge_text(r, points.size(), out_dir) << '\n';
    report_failed_checks(r, points, source);
    if (!r.missing.empty()) {
        std::cerr << "learn2drive sweep: " << r.missing.size() << " point(s) not finished, e.g. point "
                  << r.missing.front() << " (" << point_id(points[r.missing.front()]) << ")\n";
        return kExitInternalError;
    }
    return r.failed_check.empty() ? kExitOk : kExitInternalError;
}

/// Runs the points (all, or with single_point only point_index, as a job-array task does) and merges
/// them into out_dir/results.csv (not for a single point).
int run_sweep(const std::vector<Point>& points, const Grid& grid, const fs::path& out_dir, const std::string& exe,
              const std::string& grid_path, bool single_point, long long point_index, int workers,
              const std::string& progress_mode) {
    SweepSettings settings;
    settings.out_dir = out_dir;
    settings.learn2drive = exe;
    settings.progress = &std::cerr;
    settings.progress_bar = progress_bar(progress_mode, isatty(STDERR_FILENO));
    settings.run_settings = point_run_settings;
    std::vector<std::size_t> indices;
    if (single_point) {
        if (point_index < 0 || static_cast<std::size_t>(point_index) >= points.size())
            throw InputError("--point: " + std::to_string(point_index) + " is outside 0.." +
                       std::to_string(points.size() - 1));
        indices = {static_cast<std::size_t>(point_index)};
        settings.workers = 1;
        settings.local_sweep = false;
        settings.progress_bar = false;
    } else {
        // Written by run_points once DIR's lock is held: a sweep refused by the lock changes nothing.
        if (fs::absolute(out_dir / "grid.txt").lexically_normal() != fs::absolute(grid_path).lexically_normal())
            settings.grid_text = read_regular_file(grid_path, kMaxGridFileBytes, "grid file");
        indices = all_indices(points.size());
        settings.workers = workers;
    }
    // A whole-grid sweep holds DIR's lock over its runs and the merge after them (it was released
    // in between, where another sweep or a --merge could start; noticed by the review of --merge's lock).
    std::optional<FileLock> lock;
    if (settings.local_sweep) {
        std::error_code ec;
        fs::create_directories(out_dir, ec);
        if (ec) throw OutputError("--out: cannot create " + out_dir.string() + ": " + ec.message());
        lock = lock_sweep_dir(out_dir);
        settings.lock_held = true;
    }
    const SweepReport r = run_points(points, indices, settings);
    for (const auto& f : r.failures) std::cerr << "learn2drive sweep: " << f << '\n';
    if (r.interrupted_by) {
        std::cerr << "learn2drive sweep: interrupted; " << r.finished << " point(s) finished in this run are kept, "
                  << "rerun the same command to resume\n";
        return 128 + r.interrupted_by;
    }
    // Points refused by run as bad input (a grid value such as an unknown controller) make it an
    // input problem of the grid: exit 2, as run itself would.
    const int failed_code = !r.failed ? kExitOk : r.failed_bad_input == r.failed ? kExitBadInput : kExitInternalError;
    if (single_point) return failed_code;
    const SharedRunSources source = shared_runs(points, point_run_settings);
    const MergeReport m = merge_results(points, grid.names(), out_dir, source);
    std::cout << "sweep: " << r.finished << " run, " << (r.linked ? std::to_string(r.linked) + " linked, " : "")
              << r.skipped << " skipped, " << r.failed << " failed in "
              << seconds_text(r.seconds) << "; " << merge_text(m, points.size(), out_dir) << '\n';
    // A point that ran but fails its check at the merge (an input edited while it ran: a break-it
    // review's sweep said "merged 4 of 6", exit 0, naming none) is named, and the sweep exits 1,
    // as --merge does; a rerun re-runs it.
    report_failed_checks(m, points, source);
    return failed_code != kExitOk ? failed_code : m.failed_check.empty() ? kExitOk : kExitInternalError;
}

int sweep_main(const std::vector<std::string>& args) {
    const InterruptScope interrupts;  // SIGINT/SIGTERM/SIGHUP: children stopped, work dirs removed, 128 + signal
    std::string grid_path, out, emit, progress_mode;
    int workers = 0;
    long long point_index = -1;
    SlurmOptions slurm;
    long long slurm_max_array = static_cast<long long>(slurm.max_array);
    std::string binary;
    po::options_description desc("learn2drive sweep options");
    // clang-format off
    desc.add_options()
        ("help,h", "show this help")
        ("grid", po::value(&grid_path), "grid file: lines 'name = v1, v2', ranges a:b:n (linspace) and a..b (integers); see the sweep guide (below the usage line)")
        ("out", po::value(&out), "sweep directory: points/<id>/ per point, results.csv, grid.txt")
        ("workers", po::value(&workers)->default_value(0), "worker processes, one learn2drive run each (0 = core count)")
        ("point", po::value(&point_index), "run only point INDEX (0-based; what a job-array task does), no merge")
        ("merge", "only merge the finished points into DIR/results.csv")
        ("emit", po::value(&emit), "write a job script instead of running: slurm (DIR/sweep.slurm) | parallel (DIR/sweep-parallel.sh)")
        ("list", "print the points (index, id, options) and exit")
        ("progress", po::value(&progress_mode)->default_value("auto"), "auto (bar on a terminal) | bar | lines");
    po::options_description cluster("job scripts (--emit)");
    cluster.add_options()
        ("binary", po::value(&binary), "learn2drive executable the tasks run, absolute (default: this one; deploy an installed, portable build: the sweep guide)")
        ("slurm-time", po::value(&slurm.time), "#SBATCH --time per task, Slurm's format (e.g. 00:30:00, 1-00:00:00)")
        ("slurm-mem", po::value(&slurm.mem), "#SBATCH --mem per task (e.g. 2G)")
        ("slurm-partition", po::value(&slurm.partition), "#SBATCH --partition")
        ("slurm-account", po::value(&slurm.account), "#SBATCH --account")
        ("slurm-setup", po::value(&slurm.setup)->composing(), "shell line each task runs first, e.g. 'module load sumo' (repeatable, in order)")
        ("slurm-max-array", po::value(&slurm_max_array)->default_value(slurm_max_array), "largest job array; more points are split into several arrays (Slurm's MaxArraySize is 1001 by default)")
        ("slurm-throttle", po::value(&slurm.throttle)->default_value(0), "at most N tasks at once (%N; 0 = no limit)");
    desc.add(cluster);
    // clang-format on
    po::variables_map vm;
    if (!parse_subcommand_options(args, desc, "usage: learn2drive sweep --grid FILE --out DIR [--workers N] [--point I | --merge | --emit slurm|parallel]\n"
                                  "Grid files, point folders and cluster use: " + kSweepGuide, vm)) return kExitOk;
    if (grid_path.empty()) throw InputError("--grid: required (the grid file)");
    if (out.empty() && !vm.count("list")) throw InputError("--out: required (the sweep directory)");
    if (workers < 0) throw InputError("--workers: must be >= 0");
    check_at_most(workers, kMaxWorkers, "--workers", "processes");
    if (!emit.empty() && emit != "slurm" && emit != "parallel") throw InputError("--emit: expected slurm or parallel, got '" + emit + "'");
    progress_bar(progress_mode, false);  // checked before anything runs
    check_mode_options(vm, emit);
    if (slurm_max_array < 1) throw InputError("--slurm-max-array: must be >= 1");
    slurm.max_array = static_cast<std::size_t>(slurm_max_array);
    if (emit == "slurm") validate(slurm);
    if (vm.count("binary")) {
        if (binary.empty() || binary.front() != '/') throw InputError("--binary: must be an absolute path (the nodes run it), got '" + binary + "'");
        std::error_code ec;  // a name too long for the filesystem is "does not exist here", not an internal error
        if (fs::is_directory(binary, ec)) throw InputError("--binary: " + binary + " is a directory, not the learn2drive executable");
        if (fs::exists(binary, ec) && access(binary.c_str(), X_OK) != 0) throw InputError("--binary: " + binary + " is not executable");
    }

    const std::string exe = self_executable();
    const Grid grid = load_grid(grid_path);
    check_option_names(grid, run_option_names(exe));
    const std::vector<Point> points = grid.points();
    const int workers_given = workers;  // for --emit parallel: 0 = the running node's core count, not this one's
    if (workers == 0) workers = default_workers();

    if (vm.count("list")) {
        for (std::size_t i = 0; i < points.size(); ++i) {
            std::cout << i << ' ' << point_id(points[i]);
            for (const auto& [k, v] : points[i].settings) std::cout << ' ' << printable_message(k) << '=' << printable_message(v);  // a NUL or an ESC in a value, escaped (a break-it review: raw)
            std::cout << '\n';
        }
        return kExitOk;
    }
    const fs::path out_dir = out;
    {
        if (vm.count("merge") == 0) refuse_foreign_files(out_dir, grid_path);
        if (vm.count("merge") == 0 && vm.count("point") == 0) check_a_point_runs(points, grid_path, out_dir, !emit.empty());
        if (!emit.empty())
            return emit_job_scripts(emit, slurm, binary, exe, out, grid_path, points.size(),
                                    workers_given);
        if (vm.count("merge")) return merge_only(points, grid, out_dir);
        return run_sweep(points, grid, out_dir, exe, grid_path, vm.count("point") > 0, point_index, workers, progress_mode);
    }
}

const CommandRegistrar registrar("sweep", "run a grid of runs in parallel worker processes (resumable; Slurm/GNU parallel scripts)",
                                 sweep_main);

}  // namespace
}  // namespace l2d::cli
