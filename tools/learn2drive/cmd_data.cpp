// `learn2drive data <action>`: tools on measured trajectory files (OpenACC, ARED or CIRCLES I-24 layout).
//   data lead-profile  writes a `t_s,speed_mps` lead profile (t from 0) for one vehicle and
//                      window, plus a FILE.provenance.md sidecar saying where it came from; the
//                      window may run across segments that continue each other (leader changes,
//                      holes up to kMaxInterpolatedHole_s), see speed_series_from
//   data consistency   prints, per vehicle pair, how well d gap/dt matches the speed difference
// Exit codes (command.h): 0 ok, 2 bad option or malformed/unsuitable file (one line on stderr).
#include "bridge/lead_profile.h"
#include "common/atomic_file.h"
#include "tools/data/consistency.h"
#include "tools/data/data_error.h"
#include "tools/data/load_dataset.h"
#include "tools/data/platoon_roles.h"
#include "tools/data/resample.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/options_text.h"

#include "common/csv.h"
#include "common/output_path.h"
#include "common/format.h"

#include <boost/program_options.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

namespace po = boost::program_options;
using namespace l2d::data;

namespace {


/// "learn2drive data <args...>" as typed (args[0] is the action).
std::string command_line(const std::vector<std::string>& args) {
    std::string out = "learn2drive data";
    for (const auto& a : args) out += " " + a;
    return out;
}

std::string segment_list(const VehicleTrajectory& v) {
    std::string out;
    for (const auto& s : v.segments)
        out += (out.empty() ? "" : ", ") + ("[" + l2d::format_fixed(s.t_begin_s(), 1) + ", " + l2d::format_fixed(s.t_end_s(), 1) + "]");
    return out.empty() ? "none" : out;
}

/// A vehicle's speed on one uniform grid from t0 on: the segment holding t0 and the segments after
/// it that continue it with at most a bridgeable hole (trajectory.h: kMaxInterpolatedHole_s,
/// linearly interpolated). Segments end at leader changes too (CIRCLES radar target switches),
/// which do not interrupt the vehicle's own speed. Empty when no segment holds t0.
struct SpeedSeries {
    double t0_s = 0.0, dt_s = 0.0;
    std::vector<double> speed_mps;
    std::size_t interpolated_samples = 0;
    std::size_t segments = 0;
    double t_end_s() const { return t0_s + static_cast<double>(speed_mps.size() - 1) * dt_s; }
};

SpeedSeries speed_series_from(const VehicleTrajectory& v, double t0_s) {
    SpeedSeries out;
    for (const auto& s : v.segments) {
        if (out.speed_mps.empty()) {
            if (!(t0_s >= s.t_begin_s() - 1e-6 && t0_s <= s.t_end_s())) continue;
            out.t0_s = s.t_begin_s();
            out.dt_s = s.dt_s;
        } else {
            const double missing = std::round((s.t_begin_s() - out.t_end_s()) / out.dt_s) - 1.0;
            if (std::abs(s.dt_s - out.dt_s) > 1e-9 || missing < 0.0 || missing * out.dt_s > kMaxInterpolatedHole_s + 1e-9) break;
            const double v_a = out.speed_mps.back();
            for (int j = 1; j <= static_cast<int>(missing); ++j)
                out.speed_mps.push_back(v_a + (s.speed_mps.front() - v_a) * j / (missing + 1.0));
            out.interpolated_samples += static_cast<std::size_t>(missing);
        }
        out.speed_mps.insert(out.speed_mps.end(), s.speed_mps.begin(), s.speed_mps.end());
        out.interpolated_samples += s.interpolated_samples;
        ++out.segments;
    }
    return out;
}

int lead_profile(const std::vector<std::string>& args) {
    std::string file, format, vehicle, out_path;
    double t0_s = NAN, t1_s = NAN, dt_s = 0.0;
    po::options_description opts("data lead-profile options");
    opts.add_options()
        ("help,h", "show this help")
        ("file", po::value(&file)->required(), "trajectory file (OpenACC, ARED or CIRCLES I-24 layout)")
        ("format", po::value(&format)->default_value("auto"), "auto | openacc | ared | circles")
        ("vehicle", po::value(&vehicle), "data vehicle id (default: the platoon lead, the lowest-numbered vehicle with a measured follower)")
        ("t0", po::value(&t0_s), "window start [s, data clock] (default: start of the vehicle's first segment)")
        ("t1", po::value(&t1_s), "window end [s, data clock] (default: end of the hole-free run of segments from t0)")
        ("dt", po::value(&dt_s), "output step [s], 0.001 to 10 (default: the file's step, 0.1 s for OpenACC)")
        ("out", po::value(&out_path)->required(), "output CSV `t_s,speed_mps`; FILE.provenance.md is written next to it");
    po::variables_map vm;
    if (!l2d::cli::parse_subcommand_options(args, opts, "usage: learn2drive data lead-profile --file F --out FILE [--vehicle K] [--t0 S] [--t1 S] [--dt S]", vm))
        return l2d::kExitOk;
    l2d::cli::check_time_window(vm);
    l2d::check_output_files({{"--out", out_path}, {"--out (provenance)", out_path + ".provenance.md"}}, {{"--file", file}});
    const Dataset data = load_dataset(file, format);
    if (vehicle.empty()) vehicle = platoon_chain(data, "", 1).front();
    const VehicleTrajectory& v = data.at(vehicle);
    if (v.segments.empty()) throw DataError::at(file, 0, "vehicle " + vehicle + " has no samples");
    if (std::isnan(t0_s)) t0_s = v.segments.front().t_begin_s();
    const SpeedSeries series = speed_series_from(v, t0_s);
    if (std::isnan(t1_s) && !series.speed_mps.empty()) t1_s = series.t_end_s();
    if (series.speed_mps.empty() || !(t1_s > t0_s) || t1_s > series.t_end_s() + 1e-6)
        throw DataError::at(file, 0, "vehicle " + vehicle + ": window [" + l2d::format_fixed(t0_s, 2) + ", " +
                                         (std::isnan(t1_s) ? std::string("its end") : l2d::format_fixed(t1_s, 2)) +
                                         "] s is not inside one hole-free segment or run of joined segments (segments: " + segment_list(v) + ")");
    // The profile is written with 4 decimals: a step below 1 ms would repeat times, which run rejects.
    if (vm.count("dt") && !(dt_s >= 1e-3 && dt_s <= kMaxSampleStepS))
        throw DataError("--dt must be in [0.001, " + l2d::format_number(kMaxSampleStepS) + "] s (got " + l2d::format_number(dt_s) + ")");
    const double step_s = vm.count("dt") ? dt_s : series.dt_s;
    const double samples = std::floor((t1_s - t0_s) / step_s + 1e-9) + 1.0;
    if (samples > static_cast<double>(l2d::kMaxLeadProfileSamples))
        throw DataError("--dt: the window of " + l2d::format_fixed(t1_s - t0_s, 1) + " s at " + l2d::format_number(step_s) + " s gives " +
                        l2d::format_fixed(samples, 0) + " samples, more than run accepts (" +
                        std::to_string(l2d::kMaxLeadProfileSamples) + ")");

    std::ostringstream csv;
    csv << "t_s,speed_mps\n";
    const auto n = static_cast<std::size_t>(samples) - 1;
    for (std::size_t j = 0; j <= n; ++j) {
        const double t = static_cast<double>(j) * step_s;
        const double speed = std::max(0.0, interpolate_uniform(series.speed_mps, series.t0_s, series.dt_s, t0_s + t));
        csv << l2d::format_fixed(t, 4) << ',' << l2d::format_fixed(speed, 4) << '\n';
    }
    // What run will read: a profile that run would reject is not written (one-sample windows, a
    // speed above run's plausible maximum).
    try {
        l2d::LeadProfile::parse(csv.str(), out_path);
    } catch (const l2d::InputError& e) {
        throw DataError(std::string("not written, run --lead-profile would reject it: ") + e.what());
    }
    l2d::write_file_atomically(out_path, csv.str());

    std::ostringstream md;
    md << "# Provenance of " << out_path << "\n\n"
       << "- Made by: `" << command_line(args) << "`\n"
       << "- Source: `" << file << "` (" << data.format << " layout), data vehicle " << vehicle << ", speed column\n"
       << "- Window: [" << l2d::format_fixed(t0_s, 2) << ", " << l2d::format_fixed(t1_s, 2) << "] s of the data clock, shifted to start at t = 0; "
       << (n + 1) << " samples every " << l2d::format_fixed(step_s, 4) << " s, linearly interpolated from the " << l2d::format_fixed(series.dt_s, 3)
       << " s data (" << series.interpolated_samples << " missing source samples bridged in the "
       << (series.segments > 1 ? std::to_string(series.segments) + " joined segments" : std::string("segment")) << ")\n"
       << "- Licence: measured data; keep the source's PROVENANCE.md (attribution, citation) next to any copy.\n";
    l2d::write_file_atomically(out_path + ".provenance.md", md.str());
    // The profile's own length (its last sample), which is below the window when --dt does not divide it.
    std::cout << "wrote " << out_path << " (" << (n + 1) << " samples, " << l2d::format_fixed(static_cast<double>(n) * step_s, 1) << " s, vehicle "
              << vehicle << ")\n";
    return l2d::kExitOk;
}

int consistency(const std::vector<std::string>& args) {
    std::string file, format;
    po::options_description opts("data consistency options");
    opts.add_options()
        ("help,h", "show this help")
        ("file", po::value(&file)->required(), "trajectory file (OpenACC, ARED or CIRCLES I-24 layout)")
        ("format", po::value(&format)->default_value("auto"), "auto | openacc | ared | circles");
    po::variables_map vm;
    if (!l2d::cli::parse_subcommand_options(args, opts, "usage: learn2drive data consistency --file F", vm)) return l2d::kExitOk;

    const Dataset data = load_dataset(file, format);
    std::cout << file << ": " << data.format << " layout, step " << l2d::format_fixed(data.dt_s, 4) << " s\n";
    for (const auto& v : data.vehicles)
        std::cout << "  vehicle " << v.vehicle_id << ": " << v.sample_count() << " samples in segments "
                  << segment_list(v) << '\n';
    std::cout << "gap consistency: d gap/dt (Savitzky-Golay, +-0.5 s) vs leader speed - follower speed\n"
              << "leader,follower,samples,correlation,rms_mps,min_gap_m,max_gap_m,negative_gap_samples\n";
    for (const auto& p : consistency_report(data))
        std::cout << p.leader_id << ',' << p.follower_id << ',' << p.samples << ',' << l2d::format_fixed(p.correlation, 3) << ','
                  << l2d::format_fixed(p.rms_mps, 3) << ',' << l2d::format_fixed(p.min_gap_m, 2) << ',' << l2d::format_fixed(p.max_gap_m, 2) << ','
                  << p.negative_gap_samples << '\n';
    return l2d::kExitOk;
}

int data_main(const std::vector<std::string>& args) {
    const std::string usage =
        "usage: learn2drive data <action> [options]\n"
        "actions:\n"
        "  lead-profile  write a t_s,speed_mps lead profile from one vehicle of a trajectory file\n"
        "  consistency   per vehicle pair: correlation and RMS of d gap/dt vs the speed difference\n";
    if (args.size() < 2 || args[1] == "--help" || args[1] == "-h") {
        (args.size() < 2 ? std::cerr : std::cout) << usage;
        return args.size() < 2 ? l2d::kExitBadInput : l2d::kExitOk;
    }
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (args[1] == "lead-profile") return lead_profile(rest);
    if (args[1] == "consistency") return consistency(rest);
    std::cerr << "learn2drive data: unknown action '" << args[1] << "'\n" << usage;
    return l2d::kExitBadInput;
}

const l2d::cli::CommandRegistrar kRegisterData("data", "measured trajectories: lead-profile, consistency", data_main,
                                               /*has_actions=*/true);

}  // namespace
