// `learn2drive calibrate`: fits IDM (v0, a_max, b, s0, tau, delta) to each measured human
// follower of a platoon in a trajectory file by minimising the open-loop spacing RMSE behind its
// measured leader (grid search, then Nelder-Mead; tools/data/idm_calibration.h), on the first
// part of the data in time; reports the RMSE on the held-out later part and the default IDM's
// RMSE on both. Writes the parameter file read by `run --idm-params` and a Markdown table.
// Roles (tools/data/platoon_roles.h): v1 = lead (not fitted), v2 = the AV-role human, v3.. =
// human followers; the `*` row is the element-wise median of the v3.. fits, or the v2 fit when
// the platoon has 2 vehicles (CIRCLES I-24: v1 = the radar leader, v2 = the human test driver).
// Several files: --file may be repeated (each file is split chronologically as above and the
// parts pooled), or whole drives are held out with --holdout-file (then nothing is split: every
// --file sample is fitted) and reported on with --test-file (a second table).
// Exit codes (command.h): 0 ok, 2 bad option or malformed/unsuitable file (one line on stderr),
// 128 + signal when interrupted by SIGINT/SIGTERM/SIGHUP (nothing written).
#include "common/atomic_file.h"
#include "common/output_path.h"
#include "tools/data/data_error.h"
#include "tools/data/following_record.h"
#include "tools/data/idm_calibration.h"
#include "tools/data/idm_params_file.h"
#include "tools/data/load_dataset.h"
#include "tools/data/open_loop.h"
#include "tools/data/platoon_roles.h"
#include "tools/data/resample.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/options_text.h"

#include "common/csv.h"
#include "common/format.h"
#include "common/signals.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <thread>

namespace po = boost::program_options;
namespace fs = std::filesystem;
using namespace l2d::data;

namespace {


double duration_s(const std::vector<FollowingRecord>& records) {
    double d = 0.0;
    for (const auto& r : records) d += r.time_s.back() - r.time_s.front();
    return d;
}

double median(std::vector<double> x) {
    std::sort(x.begin(), x.end());
    const std::size_t n = x.size();
    return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

l2d::IdmParams median_params(const std::vector<l2d::IdmParams>& sets) {
    auto field = [&](double l2d::IdmParams::*m) {
        std::vector<double> x;
        for (const auto& p : sets) x.push_back(p.*m);
        return median(x);
    };
    return {field(&l2d::IdmParams::v0_mps), field(&l2d::IdmParams::a_max_mps2), field(&l2d::IdmParams::b_mps2),
            field(&l2d::IdmParams::s0_m),   field(&l2d::IdmParams::tau_s),      field(&l2d::IdmParams::delta)};
}

/// One vehicle's records pooled over files: records of chain position pos in each file.
std::vector<FollowingRecord> pooled_records(const std::vector<Dataset>& data, const std::vector<std::vector<std::string>>& chains,
                                            std::size_t pos, double t0_s, double t1_s) {
    std::vector<FollowingRecord> out;
    for (std::size_t f = 0; f < data.size(); ++f) {
        auto r = following_records(data[f], chains[f][pos], t0_s, t1_s);
        out.insert(out.end(), std::make_move_iterator(r.begin()), std::make_move_iterator(r.end()));
    }
    return out;
}

std::string joined(const std::vector<std::string>& files) {
    std::string out;
    for (const auto& f : files) out += (out.empty() ? "" : ", ") + f;
    return out;
}

/// Loaded trajectory files: each one's data and platoon chain, and their names for messages.
struct Files {
    std::vector<Dataset> data;
    std::vector<std::vector<std::string>> chains;
    std::string names;
};

/// The data window [t0_s, t1_s] (data clock) and the chronological share fitted without held-out files.
struct Window {
    double t0_s, t1_s, fit_fraction;
};

/// Per follower: the table row, the parameter file row (plus "*", the median human), the test line.
struct Fits {
    std::vector<CalibrationTableRow> table;
    std::vector<IdmParamsRow> rows;
    std::vector<std::string> test_lines;
};

/// Fits every follower of the chain (v2..vN), each on its own data, and reports it on stdout.
Fits fit_followers(const Files& fit_files, const Files& holdout, const Files& tests, const Window& w,
                  const CalibrationOptions& copt) {
    const auto& chain = fit_files.chains.front();
    Fits out;
    std::vector<l2d::IdmParams> humans;
    for (std::size_t pos = 1; pos < chain.size(); ++pos) {
        std::vector<FollowingRecord> fit, held_out;
        if (holdout.data.empty()) {
            for (std::size_t f = 0; f < fit_files.data.size(); ++f) {
                auto [a, b] = split_chronologically(following_records(fit_files.data[f], fit_files.chains[f][pos], w.t0_s, w.t1_s), w.fit_fraction);
                fit.insert(fit.end(), a.begin(), a.end());
                held_out.insert(held_out.end(), b.begin(), b.end());
            }
        } else {
            fit = pooled_records(fit_files.data, fit_files.chains, pos, w.t0_s, w.t1_s);
            held_out = pooled_records(holdout.data, holdout.chains, pos, w.t0_s, w.t1_s);
        }
        if (fit.empty() || held_out.empty())
            throw DataError::at(fit_files.names, 0, "vehicle " + chain[pos] + " has too little hole-free data behind " +
                                             chain[pos - 1] + " in the window to fit and hold out");
        const CalibrationResult r = calibrate_idm(fit, copt);
        CalibrationTableRow row;
        row.vehicle = platoon_name(pos);
        row.data_vehicle = chain[pos];
        row.params = r.params;
        row.fit_rmse_m = r.rmse_m;
        row.holdout_rmse_m = open_loop_spacing_error(r.params, held_out).rmse_m();
        row.default_fit_rmse_m = open_loop_spacing_error(l2d::IdmParams{}, fit).rmse_m();
        row.default_holdout_rmse_m = open_loop_spacing_error(l2d::IdmParams{}, held_out).rmse_m();
        row.fit_s = duration_s(fit);
        row.holdout_s = duration_s(held_out);
        out.table.push_back(row);
        out.rows.push_back({row.vehicle, r.params});
        if (pos >= 2 || chain.size() == 2) humans.push_back(r.params);
        std::cout << row.vehicle << " (data vehicle " << chain[pos] << "): grid " << r.grid_evaluations << " sets in "
                  << l2d::format_fixed(r.grid_seconds, 2) << " s (" << l2d::format_fixed(static_cast<double>(r.grid_evaluations) / r.grid_seconds, 0)
                  << " sets/s on " << copt.threads << " threads), grid best " << l2d::format_fixed(r.grid_best_rmse_m, 3)
                  << " m, refined " << l2d::format_fixed(r.rmse_m, 3) << " m after " << r.refine_evaluations
                  << " evaluations; held-out " << l2d::format_fixed(row.holdout_rmse_m, 3) << " m; default IDM "
                  << l2d::format_fixed(row.default_fit_rmse_m, 3) << " / " << l2d::format_fixed(row.default_holdout_rmse_m, 3) << " m\n";
        if (!tests.data.empty()) {
            const auto test = pooled_records(tests.data, tests.chains, pos, w.t0_s, w.t1_s);
            if (test.empty()) throw DataError::at(tests.names, 0, "vehicle " + chain[pos] + " has no hole-free data in the test files");
            const double test_rmse = open_loop_spacing_error(r.params, test).rmse_m();
            const double default_test_rmse = open_loop_spacing_error(l2d::IdmParams{}, test).rmse_m();
            out.test_lines.push_back("| " + row.vehicle + " | " + chain[pos] + " | " + l2d::format_fixed(test_rmse, 2) + " | " +
                                 l2d::format_fixed(default_test_rmse, 2) + " | " + l2d::format_fixed(duration_s(test), 1) + " |\n");
            std::cout << row.vehicle << " test: " << l2d::format_fixed(test_rmse, 3) << " m; default IDM "
                      << l2d::format_fixed(default_test_rmse, 3) << " m over " << l2d::format_fixed(duration_s(test), 1) << " s\n";
        }
    }
    if (!humans.empty()) out.rows.push_back({"*", median_params(humans)});
    return out;
}

/// The parameter file (with comments saying how it was made) and the Markdown table, both or neither.
void write_outputs(const std::vector<std::string>& args, const Files& fit_files, const Window& w,
                   const std::vector<std::string>& holdout_files, const std::vector<std::string>& test_files,
                   const CalibrationOptions& copt, const Fits& fits, const std::string& out_path,
                   const std::string& table_path) {
    const Dataset& data = fit_files.data.front();
    const auto& chain = fit_files.chains.front();
    const std::string& file = fit_files.names;
    const double t0_s = w.t0_s, t1_s = w.t1_s, fit_fraction = w.fit_fraction;
    std::string roles = "v1=" + chain[0] + " (lead, replayed)";
    for (std::size_t pos = 1; pos < chain.size(); ++pos)
        roles += ", " + platoon_name(pos) + "=" + chain[pos] + (pos == 1 ? " (AV role)" : "");
    std::string command = "learn2drive";
    for (const auto& a : args) command += " " + a;
    const std::string window = "[" + (std::isfinite(t0_s) ? l2d::format_fixed(t0_s, 1) : std::string("start")) + ", " +
                               (std::isfinite(t1_s) ? l2d::format_fixed(t1_s, 1) : std::string("end")) + "] s (data clock)";
    const std::vector<std::string> comments = {
        "IDM parameters calibrated by learn2drive calibrate (open-loop spacing RMSE behind the measured leader)",
        "source: " + file + " (" + data.format + " layout); data vehicles: " + roles,
        holdout_files.empty()
            ? "window: " + window + "; first " + l2d::format_fixed(100 * fit_fraction, 0) + " % of each vehicle's data fitted, rest held out"
            : "window: " + window + "; all data of the source files fitted; held out: " + joined(holdout_files) +
                  (test_files.empty() ? std::string() : "; test: " + joined(test_files)),
        "step: " + l2d::format_fixed(data.dt_s, 4) + " s, semi-implicit Euler; grid " + std::to_string(copt.grid_points) +
            " per parameter then Nelder-Mead from the best " + std::to_string(copt.refine_starts) + " grid points",
        std::string("seed: none (deterministic); '*' = ") +
            (chain.size() == 2 ? "the v2 fit (2-vehicle data: v2 is the only human follower)" : "element-wise median of the v3.. fits") +
            " (default for other vehicles); v0 bounds " + l2d::format_fixed(copt.bounds.v0_mps.lo, 1) + "-" +
            l2d::format_fixed(copt.bounds.v0_mps.hi, 1) + " m/s",
        "command: " + command,
    };
    l2d::throw_if_interrupted();  // before the first output: both files or neither
    l2d::write_file_atomically(out_path, format_idm_params_csv(comments, fits.rows));

    std::string md = "# IDM calibration: " + file + "\n\n";
    md += "Platoon: " + roles + ". Window " + window +
          (holdout_files.empty()
               ? "; fitted on the first " + l2d::format_fixed(100 * fit_fraction, 0) +
                     " % of each follower's hole-free data, RMSE also on the held-out rest."
               : "; fitted on all hole-free data of the source files, RMSE also on the held-out files " + joined(holdout_files) + ".") +
          " Default IDM = v0 30, a_max 1.0, "
          "b 1.5, s0 2, tau 1.0, delta 4. Spacing RMSE in m, open loop behind the measured leader at dt " +
          l2d::format_fixed(data.dt_s, 4) + " s.\n\n";
    md += format_calibration_table(fits.table);
    if (!fits.test_lines.empty()) {
        md += "\nTest files (" + joined(test_files) + "), same parameters:\n\n| veh | data vehicle | test RMSE (m) | default IDM test RMSE (m) | test (s) |\n|---|---|---|---|---|\n";
        for (const auto& l : fits.test_lines) md += l;
    }
    md += "\nMade by: `" + command + "`\n";
    l2d::write_file_atomically(table_path, md);
}

/// --table's default: --out with .md instead of .csv. --out x.md wrote the CSV as x.md and the
/// table as x.md.md (a break-it review): the parameters are CSV, so a Markdown name for them is a
/// slip, a DataError before anything runs.
std::string default_table_path(const std::string& out_path) {
    if (out_path.size() > 3 && out_path.substr(out_path.size() - 3) == ".md")
        throw DataError("--out " + out_path + ": is the parameters' CSV file, not the Markdown table (give a .csv name; "
                        "--table names the table)");
    std::string table_path = out_path;
    if (table_path.size() > 4 && table_path.substr(table_path.size() - 4) == ".csv") table_path.resize(table_path.size() - 4);
    return table_path + ".md";
}

/// --out and --table: regular files or absent, neither an input nor each other (common/output_path.h).
void check_outputs(const std::vector<std::string>& files, const std::vector<std::string>& holdout_files,
                   const std::vector<std::string>& test_files, const std::string& out_path, const std::string& table_path) {
    std::vector<l2d::NamedPath> inputs;
    for (const auto& f : files) inputs.push_back({"--file", f});
    for (const auto& f : holdout_files) inputs.push_back({"--holdout-file", f});
    for (const auto& f : test_files) inputs.push_back({"--test-file", f});
    l2d::check_output_files({{"--out", out_path}, {"--table", table_path}}, inputs);
}

/// A held-out or test file that is also a --file would report the fit as its held-out error
/// (a break-it review): DataError naming it. So is a file given twice (--file A --file A doubled the
/// fitted seconds; --holdout-file B --test-file B reported the held-out data as the test).
void check_not_fitted(const std::vector<std::string>& files, const std::vector<std::string>& holdout_files,
                      const std::vector<std::string>& test_files) {
    std::vector<std::pair<std::string, fs::path>> seen;  // option, file
    for (const auto& [option, paths] :
         {std::pair{"--file", &files}, {"--holdout-file", &holdout_files}, {"--test-file", &test_files}})
        for (const auto& path : *paths) {
            const fs::path canonical = fs::weakly_canonical(path);
            for (const auto& [first, other] : seen)
                if (other == canonical)
                    throw DataError(std::string(option) + " " + path +
                                    (first == std::string("--file") && option != std::string("--file")
                                         ? ": is also a --file (a held-out file is not fitted)"
                                         : ": is given twice (also as " + first + "; each file once)"));
            seen.emplace_back(option, canonical);
        }
}

int calibrate(const std::vector<std::string>& args) {
    const l2d::InterruptScope interrupts;  // SIGINT/SIGTERM/SIGHUP: stops at the next check, writes nothing
    std::vector<std::string> files, holdout_files, test_files;
    std::string format, lead, out_path, table_path;
    std::size_t vehicles = 5;
    double t0_s = -std::numeric_limits<double>::infinity(), t1_s = std::numeric_limits<double>::infinity();
    double fit_fraction = 0.7, dt_s = 0.0;
    CalibrationOptions copt;
    copt.threads = std::max(1u, std::thread::hardware_concurrency());
    po::options_description opts("calibrate options");
    opts.add_options()
        ("help,h", "show this help")
        ("file", po::value(&files)->required()->composing(), "trajectory file (OpenACC, ARED or CIRCLES I-24 layout); repeat for several (their data are pooled)")
        ("holdout-file", po::value(&holdout_files)->composing(), "file held out whole instead of the chronological split (repeatable); then every --file sample is fitted")
        ("test-file", po::value(&test_files)->composing(), "file only reported on, in a second table (repeatable; needs --holdout-file)")
        ("format", po::value(&format)->default_value("auto"), "auto | openacc | ared | circles")
        ("lead", po::value(&lead), "data vehicle id of the platoon lead v1 (default: lowest-numbered vehicle with a measured follower)")
        ("vehicles", po::value(&vehicles)->default_value(5), "platoon size; v2..vN are calibrated [count, >= 2]")
        ("t0", po::value(&t0_s), "window start [s, data clock] (default: start of the file)")
        ("t1", po::value(&t1_s), "window end [s, data clock] (default: end of the file)")
        ("fit-fraction", l2d::cli::value_with_default(&fit_fraction, 0.7), "chronological share of each vehicle's data used for fitting; the rest is held out, strictly between 0 and 1")
        ("dt", po::value(&dt_s), "simulation step [s], 0.001 to 10; data are resampled to it (default: the file's step, 0.1 s for OpenACC)")
        ("v0-max", l2d::cli::value_with_default(&copt.bounds.v0_mps.hi, copt.bounds.v0_mps.hi), "upper bound of v0 [m/s, at most 70]; freeway data need about 45 (lower bound 5)")
        ("grid-points", po::value(&copt.grid_points)->default_value(7), "grid values per parameter [count, 2-12]; 7 -> 117,649 sets")
        ("refine-starts", po::value(&copt.refine_starts)->default_value(3), "Nelder-Mead starts from the best grid points [count, 1-1000]")
        ("threads", po::value(&copt.threads)->default_value(copt.threads), "worker threads for the grid search [count, 1-1024]")
        ("out", po::value(&out_path)->required(), "parameter file to write (CSV, read by run --idm-params)")
        ("table", po::value(&table_path), "Markdown table to write (default: --out with .md instead of .csv)");
    po::variables_map vm;
    if (!l2d::cli::parse_subcommand_options(
            args, opts,
            "usage: learn2drive calibrate --file F --out PARAMS.csv [options]\n\n"
            "Bounds: v0 5-30 m/s (--v0-max), a_max 0.3-3 m/s^2, b 0.5-3 m/s^2, s0 0.5-5 m, tau 0.3-2.5 s, delta 1-6.\n"
            "Objective: open-loop spacing RMSE [m] behind the measured leader (semi-implicit Euler).",
            vm))
        return l2d::kExitOk;
    l2d::cli::check_time_window(vm);
    if (vehicles < 2) throw DataError("--vehicles must be >= 2");
    if (!(fit_fraction > 0.0 && fit_fraction < 1.0)) throw DataError("--fit-fraction must be in (0, 1)");
    if (copt.threads < 1 || copt.threads > kMaxCalibrationThreads)
        throw DataError("--threads must be in [1, " + std::to_string(kMaxCalibrationThreads) + "] (got " +  // -1 wraps:
                        (copt.threads > 0x7fffffffu ? std::string("a negative number") : std::to_string(copt.threads)) + ")");
    if (copt.grid_points < 2 || copt.grid_points > kMaxGridPointsPerParameter)
        throw DataError("--grid-points must be in [2, " + std::to_string(kMaxGridPointsPerParameter) + "]");
    if (vm.count("dt") && !(dt_s >= kMinSampleStepS && dt_s <= kMaxSampleStepS))
        throw DataError("--dt must be in [" + l2d::format_number(kMinSampleStepS) + ", " + l2d::format_number(kMaxSampleStepS) +
                        "] s (got " + l2d::format_number(dt_s) + ")");
    if (!(copt.bounds.v0_mps.hi > copt.bounds.v0_mps.lo)) throw DataError("--v0-max must be above the lower bound of 5 m/s");
    // The fitted humans are IDM drivers that run checks as plausible (controller/idm.h: v0 <= 70 m/s).
    if (!(copt.bounds.v0_mps.hi <= 70.0))
        throw DataError("--v0-max must be at most 70 m/s (got " + l2d::format_number(copt.bounds.v0_mps.hi) + ")");
    // At least one start: 0 ran one all the same while the table's header said "from the best 0".
    if (copt.refine_starts < 1 || copt.refine_starts > 1000)
        throw DataError("--refine-starts must be in [1, 1000] (got " + std::to_string(copt.refine_starts) + ")");
    if (!holdout_files.empty() && !vm["fit-fraction"].defaulted())
        throw DataError("--fit-fraction and --holdout-file exclude each other (held-out files replace the chronological split)");
    if (!test_files.empty() && holdout_files.empty()) throw DataError("--test-file needs --holdout-file");
    check_not_fitted(files, holdout_files, test_files);
    if (table_path.empty()) table_path = default_table_path(out_path);
    check_outputs(files, holdout_files, test_files, out_path, table_path);

    const auto load = [&](const std::vector<std::string>& paths) {
        Files loaded;
        loaded.names = joined(paths);
        for (const auto& path : paths) {
            Dataset d = load_dataset(path, format);
            if (vm.count("dt")) d = resample(d, dt_s);
            loaded.chains.push_back(platoon_chain(d, lead, vehicles));
            loaded.data.push_back(std::move(d));
        }
        return loaded;
    };
    const Files fit_files = load(files), holdout = load(holdout_files), tests = load(test_files);
    const Fits fits = fit_followers(fit_files, holdout, tests, Window{t0_s, t1_s, fit_fraction}, copt);

    write_outputs(args, fit_files, Window{t0_s, t1_s, fit_fraction}, holdout_files, test_files, copt, fits, out_path,
                  table_path);
    std::cout << "wrote " << out_path << " and " << table_path << '\n';
    return l2d::kExitOk;
}

const l2d::cli::CommandRegistrar kRegisterCalibrate("calibrate", "fit IDM followers to measured trajectories (spacing RMSE)",
                                                    calibrate);

}  // namespace
