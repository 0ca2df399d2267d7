#include "tools/sweep/sweep_runner.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/file_lock.h"
#include "common/signals.h"
#include "tools/sweep/point_id.h"
#include "tools/sweep/point_store.h"
#include "tools/sweep/process_pool.h"
#include "tools/sweep/progress.h"

#include <signal.h>

#include <chrono>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

namespace l2d::sweep {
namespace fs = std::filesystem;

FileLock lock_sweep_dir(const fs::path& dir) {
    const std::string path = (dir / ".sweep.lock").string();
    std::optional<FileLock> lock = FileLock::try_take(path);
    if (!lock) throw OutputError(dir.string() + " is in use by another learn2drive sweep (lock " + path + ")");
    return std::move(*lock);
}

namespace {

std::string last_line_of(const fs::path& log) {
    const std::optional<std::string> text = try_read_whole_file(log);
    if (!text) return "(no log)";
    std::istringstream in(*text);
    std::string line, last = "(empty log)";
    while (std::getline(in, line))
        if (!line.empty()) last = line;
    return last;
}

}  // namespace

std::vector<std::size_t> all_indices(std::size_t n) {
    std::vector<std::size_t> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = i;
    return v;
}

int default_workers() {
    const unsigned n = std::thread::hardware_concurrency();
    return n == 0 ? 1 : static_cast<int>(n);
}

std::string self_executable() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw InternalError("cannot find the learn2drive executable (/proc/self/exe)");
    return p.string();
}

namespace {

/// The points of `indices` still to run: not finished, or finished but failing their check (their
/// folder is removed, the rerun noted in report.rerun and on `out`); finished ones count as skipped.
/// A point of its own run (`source` empty) whose folder is a link (of a grid that shared it) is run,
/// and said. A linked point (shared_runs.h) fails its check when its shared run does: it is linked
/// again after that run's rerun, or, when this invocation does not run that point (a job-array
/// task), reported failed (re-linking it to the same run said "re-running it", exit 0).
std::vector<std::size_t> points_to_run(const std::vector<Point>& points, const std::vector<std::size_t>& indices,
                                       const std::vector<std::optional<std::size_t>>& source, PointStore& store,
                                       std::ostream& out, SweepReport& report) {
    std::vector<std::size_t> todo;
    InputHashCache inputs;
    const std::set<std::size_t> here(indices.begin(), indices.end());
    const auto name = [&](std::size_t i) { return "point " + std::to_string(i) + " (" + point_id(points.at(i)) + ")"; };
    // Every finished point's check first: one whose input cannot be read here refuses the whole
    // invocation before any point is touched (PointProblem::input_unreadable).
    std::map<std::size_t, PointProblem> problems;
    std::string unreadable;
    std::size_t unreadable_count = 0;
    for (std::size_t i : indices) {
        const std::string id = point_id(points.at(i));
        if ((!source.at(i) && store.is_link(id)) || !store.is_done(id)) continue;
        const PointProblem& problem = problems[i] = finished_point_problem(store.final_dir(id), points.at(i), inputs);
        if (!problem.input_unreadable) continue;
        if (unreadable_count++ == 0) unreadable = name(i) + ": " + problem.text;
    }
    if (unreadable_count > 0) throw InputError(refusal_for_unreadable_input(unreadable, unreadable_count, store.out_dir()));
    for (std::size_t i : indices) {
        const std::string id = point_id(points.at(i));
        if (!source.at(i) && store.is_link(id)) {
            out << "learn2drive: " << name(i) << " is a link to another point's run, but a run of its own in this grid: "
                << "running it\n";
            store.remove_finished(id);
        }
        if (!store.is_done(id)) {
            todo.push_back(i);
            continue;
        }
        const std::string problem = problems[i].text;
        if (problem.empty()) {
            ++report.skipped;
            continue;
        }
        const std::string why = problem.rfind("input ", 0) == 0 ? problem : "fails its check (" + problem + ")";
        if (const std::optional<std::size_t> s = source.at(i)) {
            const std::string what = name(i) + " shares the run of " + name(*s) + ", which " + why;
            if (!here.count(*s)) {
                report.failures.push_back(what + "; run point " + std::to_string(*s) + " again");
                ++report.failed;
                continue;
            }
            report.rerun.push_back(what);
            out << "learn2drive: " << what << "; linking it again when that point has run\n";
        } else {
            report.rerun.push_back(name(i) + " " + why);
            out << "learn2drive: " << report.rerun.back() << "; re-running it\n";
        }
        store.remove_finished(id);
        todo.push_back(i);
    }
    return todo;
}

/// Takes the points sharing another's run (`source`, shared_runs.h) out of `todo`: linked now when
/// that point is not run in this invocation (done, or a job-array task's: the link resolves once it
/// commits); the others are returned, by the point being run now whose commit they wait for. Says
/// how many on `out`.
std::multimap<std::size_t, std::size_t> take_shared_runs(const std::vector<Point>& points,
                                                         const std::vector<std::optional<std::size_t>>& source,
                                                         std::vector<std::size_t>& todo, PointStore& store,
                                                         std::ostream& out, SweepReport& report) {
    std::multimap<std::size_t, std::size_t> waiting;
    const std::set<std::size_t> running(todo.begin(), todo.end());
    std::vector<std::size_t> own;
    std::string example;
    std::size_t count = 0;
    for (std::size_t i : todo) {
        const std::optional<std::size_t> s = source[i];
        if (!s) {
            own.push_back(i);
            continue;
        }
        if (example.empty())
            example = "point " + std::to_string(i) + " (" + point_id(points[i]) + ") -> point " + std::to_string(*s) +
                      " (" + point_id(points[*s]) + ")";
        ++count;
        if (running.count(*s)) {
            waiting.emplace(*s, i);
            continue;
        }
        store.link(point_id(points[i]), point_id(points[*s]));
        ++report.linked;
    }
    todo = std::move(own);
    if (count > 0)
        out << "learn2drive sweep: " << count << " point(s) differ from an earlier point only in options their controller "
            << "does not read (phi, another controller's CONTROLLER.NAME parameter): each is linked to that point's run instead of running it again ("
            << example << ")\n";
    return waiting;
}

/// How a run that ended by signal `sig` ended: "killed by SIGKILL" for a signal sent to it (the
/// OOM killer, kill, a node's shutdown), "died of SIGSEGV (core dumped?)" for one of a crash
/// (a break-it review: such a point was reported as "(empty log)" alone).
std::string death_text(int sig) {
    const bool crash = sig == SIGSEGV || sig == SIGABRT || sig == SIGBUS || sig == SIGFPE || sig == SIGILL;
    return crash ? "died of " + signal_name(sig) + " (core dumped?)" : "killed by " + signal_name(sig);
}

/// Why a point's run in work directory `temp` failed: the last line of its log (after how it died
/// when signal `sig` ended it), naming the copy of its settings discard() keeps (`kept_cfg`) where
/// run named its --config file, the point's temporary settings (issue 13 point 8: never a
/// temporary file), then the kept log and settings.
std::string failure_text(const fs::path& temp, const fs::path& kept_cfg_path, int sig) {
    std::string why = last_line_of(temp / "run.log");
    // A run that died before its start line (printed, and flushed, once the engine has loaded:
    // SUMO's start-up) has an empty log: nothing was lost, it had printed nothing.
    if (sig)
        why = death_text(sig) + (why == "(empty log)" ? " before printing anything"
                                 : why == "(no log)"  ? " (no log)"
                                                      : "; the log's last line: " + why);
    const std::string temp_cfg = (temp / "point.cfg").string(), kept_cfg = kept_cfg_path.string();
    for (auto at = why.find(temp_cfg); at != std::string::npos; at = why.find(temp_cfg, at + kept_cfg.size()))
        why.replace(at, temp_cfg.size(), kept_cfg);
    // The kept log is named whatever the run said (a message about an option names no file).
    const std::string kept_log = (fs::path(kept_cfg).replace_extension(".log")).string();
    return why + " (log: " + kept_log + ", settings: " + kept_cfg + ")";
}

}  // namespace

SweepReport run_points(const std::vector<Point>& points, const std::vector<std::size_t>& indices,
                       const SweepSettings& settings) {
    const auto start = std::chrono::steady_clock::now();
    std::error_code ec;
    fs::create_directories(settings.out_dir, ec);
    if (ec) throw OutputError("--out: cannot create " + settings.out_dir.string() + ": " + ec.message());
    std::optional<FileLock> lock;
    if (settings.local_sweep && !settings.lock_held) lock = lock_sweep_dir(settings.out_dir);
    PointStore store(settings.out_dir);  // points/ first: a folder with grid.txt and no points/ is not a sweep's
    if (settings.local_sweep && settings.grid_text) write_file_atomically(settings.out_dir / "grid.txt", *settings.grid_text);
    store.remove_stale_temps();  // this host's killed processes', a job-array task's too (a break-it review)
    std::ostringstream sink;
    std::ostream& out = settings.progress ? *settings.progress : sink;
    SweepReport report;
    report.total = indices.size();
    const std::vector<std::optional<std::size_t>> source =
        settings.run_settings ? shared_runs(points, settings.run_settings) : std::vector<std::optional<std::size_t>>(points.size());
    std::vector<std::size_t> todo = points_to_run(points, indices, source, store, out, report);
    const std::multimap<std::size_t, std::size_t> waiting = take_shared_runs(points, source, todo, store, out, report);
    const std::size_t shared = report.linked + waiting.size();
    Progress progress(out, settings.progress_bar, todo.size(), report.skipped, settings.workers, shared);

    struct InFlight {
        std::size_t index;
        std::string id;
        fs::path temp;
    };
    std::map<std::size_t, InFlight> in_flight;  // by job tag
    std::size_t next = 0;
    ProcessPool pool(settings.workers);
    const bool complete = pool.run(
        [&]() -> std::optional<ChildJob> {
            if (next >= todo.size()) return std::nullopt;
            const std::size_t index = todo[next++];
            const Point& p = points[index];
            InFlight f{index, point_id(p), {}};
            f.temp = store.make_temp(f.id);
            write_file_atomically(f.temp / "point.cfg", point_config_text(p));
            ChildJob job;
            job.argv = {settings.learn2drive, "run", "--config", (f.temp / "point.cfg").string(), "--out",
                        f.temp.string(), "--record-dir", store.final_dir(f.id).string()};
            job.log_path = (f.temp / "run.log").string();
            job.tag = index;
            in_flight[index] = f;
            return job;
        },
        [&](const ChildResult& r) {
            const InFlight f = in_flight.at(r.tag);
            in_flight.erase(r.tag);
            const std::string what = "point " + std::to_string(f.index) + " (" + f.id + ")";
            const bool ran = (r.exit_code == 0 || r.exit_code == 3) && fs::exists(f.temp / "summary.csv");
            if (ran) {
                store.commit(f.temp, f.id);
                ++report.finished;
                for (auto [at, end] = waiting.equal_range(f.index); at != end; ++at, ++report.linked)
                    store.link(point_id(points[at->second]), f.id);
                progress.point_finished(what, r.seconds, true);
                return;
            }
            const bool killed_by_us = pool.interrupt_signal() != 0;  // stopped by the sweep's interrupt
            if (killed_by_us) {
                store.discard(f.temp, f.id, false);
                return;
            }
            report.failures.push_back(what + ": " + failure_text(f.temp, store.failed_config(f.id), r.signal));
            store.discard(f.temp, f.id, true);
            ++report.failed;
            if (r.exit_code == kExitBadInput) ++report.failed_bad_input;
            for (auto [at, end] = waiting.equal_range(f.index); at != end; ++at, ++report.failed) {
                report.failures.push_back("point " + std::to_string(at->second) + " (" + point_id(points[at->second]) +
                                          "): shares the run of " + what + ", which failed");
                if (r.exit_code == kExitBadInput) ++report.failed_bad_input;
            }
            progress.point_finished(what, r.seconds, false);
        });
    progress.finish();
    if (!complete) report.interrupted_by = pool.interrupt_signal();
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace l2d::sweep
