// `learn2drive calibrate`: fits IDM (v0, a_max, b, s0, tau, delta) to each measured human
// follower of a platoon in a trajectory file by minimising the open-loop spacing RMSE behind its
// measured leader (grid search, then Nelder-Mead; tools/data/idm_calibration.h), on the first
// part of the data in time; reports the RMSE on the held-out later part and the default IDM's
// RMSE on both. Writes the parameter file read by `run --idm-params` and a Markdown table.
// Roles (tools/data/platoon_roles.h): v1 = lead (not fitted), v2 = the AV-role human, v3.. =
// human followers; the `*` row is the element-wise median of the v3.. fits.
// Exit codes (command.h): 0 ok, 2 bad option or malformed/unsuitable file (one line on stderr).
#include "tools/data/atomic_write.h"
#include "tools/data/data_error.h"
#include "tools/data/following_record.h"
#include "tools/data/idm_calibration.h"
#include "tools/data/idm_params_file.h"
#include "tools/data/load_dataset.h"
#include "tools/data/open_loop.h"
#include "tools/data/platoon_roles.h"
#include "tools/data/resample.h"
#include "tools/learn2drive/command.h"

#include "bridge/csv.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <thread>

namespace po = boost::program_options;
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

int calibrate(const std::vector<std::string>& args) {
    std::string file, format, lead, out_path, table_path;
    std::size_t vehicles = 5;
    double t0_s = -std::numeric_limits<double>::infinity(), t1_s = std::numeric_limits<double>::infinity();
    double fit_fraction = 0.7, dt_s = 0.0;
    CalibrationOptions copt;
    copt.threads = std::max(1u, std::thread::hardware_concurrency());
    po::options_description opts("calibrate options");
    opts.add_options()
        ("help,h", "show this help")
        ("file", po::value(&file)->required(), "trajectory file (OpenACC or ARED layout)")
        ("format", po::value(&format)->default_value("auto"), "auto | openacc | ared")
        ("lead", po::value(&lead), "data vehicle id of the platoon lead v1 (default: lowest-numbered vehicle with a measured follower)")
        ("vehicles", po::value(&vehicles)->default_value(5), "platoon size; v2..vN are calibrated [count, >= 2]")
        ("t0", po::value(&t0_s), "window start [s, data clock] (default: start of the file)")
        ("t1", po::value(&t1_s), "window end [s, data clock] (default: end of the file)")
        ("fit-fraction", po::value(&fit_fraction)->default_value(0.7), "chronological share of each vehicle's data used for fitting; the rest is held out [0-1]")
        ("dt", po::value(&dt_s), "simulation step [s]; data are resampled to it (default: the file's step, 0.1 s for OpenACC)")
        ("grid-points", po::value(&copt.grid_points)->default_value(7), "grid values per parameter [count, >= 2]; 7 -> 117,649 sets")
        ("refine-starts", po::value(&copt.refine_starts)->default_value(3), "Nelder-Mead starts from the best grid points [count]")
        ("threads", po::value(&copt.threads)->default_value(copt.threads), "worker threads for the grid search [count]")
        ("out", po::value(&out_path)->required(), "parameter file to write (CSV, read by run --idm-params)")
        ("table", po::value(&table_path), "Markdown table to write (default: --out with .md instead of .csv)");
    po::variables_map vm;
    if (!l2d::cli::parse_subcommand_options(
            args, opts,
            "usage: learn2drive calibrate --file F --out PARAMS.csv [options]\n\n"
            "Bounds: v0 5-30 m/s, a_max 0.3-3 m/s^2, b 0.5-3 m/s^2, s0 0.5-5 m, tau 0.3-2.5 s, delta 1-6.\n"
            "Objective: open-loop spacing RMSE [m] behind the measured leader (semi-implicit Euler).",
            vm))
        return l2d::cli::kExitOk;
    if (vehicles < 2) throw DataError("--vehicles must be >= 2");
    if (!(fit_fraction > 0.0 && fit_fraction < 1.0)) throw DataError("--fit-fraction must be in (0, 1)");
    if (copt.threads < 1) throw DataError("--threads must be >= 1");
    if (copt.grid_points < 2) throw DataError("--grid-points must be >= 2");
    if (vm.count("dt") && !(dt_s > 0.0)) throw DataError("--dt must be > 0 s");
    if (table_path.empty()) {
        table_path = out_path;
        if (table_path.size() > 4 && table_path.substr(table_path.size() - 4) == ".csv") table_path.resize(table_path.size() - 4);
        table_path += ".md";
    }

    Dataset data = load_dataset(file, format);
    if (vm.count("dt")) data = resample(data, dt_s);
    const auto chain = platoon_chain(data, lead, vehicles);

    std::vector<CalibrationTableRow> table;
    std::vector<IdmParamsRow> rows;
    std::vector<l2d::IdmParams> humans;
    for (std::size_t pos = 1; pos < chain.size(); ++pos) {
        const auto records = following_records(data, chain[pos], t0_s, t1_s);
        const auto [fit, held_out] = split_chronologically(records, fit_fraction);
        if (fit.empty() || held_out.empty())
            throw DataError::at(file, 0, "vehicle " + chain[pos] + " has too little hole-free data behind " +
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
        table.push_back(row);
        rows.push_back({row.vehicle, r.params});
        if (pos >= 2) humans.push_back(r.params);
        std::cout << row.vehicle << " (data vehicle " << chain[pos] << "): grid " << r.grid_evaluations << " sets in "
                  << l2d::format_fixed(r.grid_seconds, 2) << " s (" << l2d::format_fixed(static_cast<double>(r.grid_evaluations) / r.grid_seconds, 0)
                  << " sets/s on " << copt.threads << " threads), grid best " << l2d::format_fixed(r.grid_best_rmse_m, 3)
                  << " m, refined " << l2d::format_fixed(r.rmse_m, 3) << " m after " << r.refine_evaluations
                  << " evaluations; held-out " << l2d::format_fixed(row.holdout_rmse_m, 3) << " m; default IDM "
                  << l2d::format_fixed(row.default_fit_rmse_m, 3) << " / " << l2d::format_fixed(row.default_holdout_rmse_m, 3) << " m\n";
    }
    if (!humans.empty()) rows.push_back({"*", median_params(humans)});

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
        "window: " + window + "; first " + l2d::format_fixed(100 * fit_fraction, 0) + " % of each vehicle's data fitted, rest held out",
        "step: " + l2d::format_fixed(data.dt_s, 4) + " s, semi-implicit Euler; grid " + std::to_string(copt.grid_points) +
            " per parameter then Nelder-Mead from the best " + std::to_string(copt.refine_starts) + " grid points",
        "seed: none (deterministic); '*' = element-wise median of the v3.. fits (default for other vehicles)",
        "command: " + command,
    };
    write_file_atomically(out_path, format_idm_params_csv(comments, rows));

    std::string md = "# IDM calibration: " + file + "\n\n";
    md += "Platoon: " + roles + ". Window " + window + "; fitted on the first " + l2d::format_fixed(100 * fit_fraction, 0) +
          " % of each follower's hole-free data, RMSE also on the held-out rest. Default IDM = v0 30, a_max 1.0, "
          "b 1.5, s0 2, tau 1.0, delta 4. Spacing RMSE in m, open loop behind the measured leader at dt " +
          l2d::format_fixed(data.dt_s, 4) + " s.\n\n";
    md += format_calibration_table(table);
    md += "\nMade by: `" + command + "`\n";
    write_file_atomically(table_path, md);
    std::cout << "wrote " << out_path << " and " << table_path << '\n';
    return l2d::cli::kExitOk;
}

int calibrate_main(const std::vector<std::string>& args) {
    try {
        return calibrate(args);
    } catch (const DataError& e) {
        std::cerr << "learn2drive calibrate: " << e.what() << '\n';
    } catch (const po::error& e) {
        std::cerr << "learn2drive calibrate: " << e.what() << '\n';
    }
    return l2d::cli::kExitBadInput;
}

const l2d::cli::CommandRegistrar kRegisterCalibrate("calibrate", "fit IDM followers to measured trajectories (spacing RMSE)",
                                                    calibrate_main);

}  // namespace
