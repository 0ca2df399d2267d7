// `learn2drive validate`: do the calibrated humans reproduce the measured platoon in the engines?
// The data's lead (v1) and its second vehicle (v2, the AV-role human) replay their measured
// speeds; v3.. are IDM humans with the calibrated parameters, started from their measured speeds
// and gaps; each follower's simulated spacing is compared with its measured spacing over the
// longest stretch where every vehicle of the platoon has hole-free data. This is the seed paper's
// validation figure turned into a number: spacing RMSE per follower, per engine, closed loop
// (followers follow simulated, not measured, leaders), next to the same run with default IDM humans.
#include "common/atomic_file.h"
#include "common/data_path.h"
#include "common/format.h"
#include "common/output_path.h"
#include "common/signals.h"
#include "bridge/cosim.h"
#include "common/error.h"
#include "bridge/lead_profile.h"
#include "bridge/run.h"
#include "bridge/scenario.h"
#include "tools/data/data_error.h"
#include "tools/data/load_dataset.h"
#include "tools/data/platoon_roles.h"
#include "tools/learn2drive/command.h"
#include "tools/learn2drive/options_text.h"

#include <boost/program_options.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace l2d::cli {
namespace {

struct Interval {
    double begin_s, end_s;
};

/// The longest interval covered by one segment of every vehicle in `chain`.
Interval common_window(const data::Dataset& d, const std::vector<std::string>& chain) {
    std::vector<Interval> common{{-1e18, 1e18}};
    for (const auto& id : chain) {
        std::vector<Interval> next;
        for (const auto& seg : d.at(id).segments)
            for (const auto& c : common) {
                const double b = std::max(c.begin_s, seg.t_begin_s()), e = std::min(c.end_s, seg.t_end_s());
                if (e > b) next.push_back({b, e});
            }
        common = next;
    }
    if (common.empty()) throw InputError(d.source_path + ": no stretch where all " + std::to_string(chain.size()) +
                                         " platoon vehicles have data");
    Interval best = common.front();
    for (const auto& c : common)
        if (c.end_s - c.begin_s > best.end_s - best.begin_s) best = c;
    return best;
}

const data::TrajectorySegment& segment_at(const data::Dataset& d, const std::string& id, double t_s) {
    for (const auto& seg : d.at(id).segments)
        if (seg.t_begin_s() <= t_s + 1e-9 && seg.t_end_s() >= t_s - 1e-9) return seg;
    throw InputError(d.source_path + ": vehicle " + id + " has no data at t = " + std::to_string(t_s));
}

double sample(const data::TrajectorySegment& seg, const std::vector<double>& values, double t_s) {
    const double pos = (t_s - seg.t_begin_s()) / seg.dt_s;
    const std::size_t k = std::min(static_cast<std::size_t>(std::max(0.0, pos)), seg.size() - 2);
    const double w = std::clamp(pos - static_cast<double>(k), 0.0, 1.0);
    return (1 - w) * values[k] + w * values[k + 1];
}

LeadProfile profile_of(const data::Dataset& d, const std::string& id, const Interval& w) {
    const auto& seg = segment_at(d, id, w.begin_s);
    std::vector<double> t, v;
    for (std::size_t k = 0; k < seg.size(); ++k)
        if (seg.time_s[k] >= w.begin_s - 1e-9 && seg.time_s[k] <= w.end_s + 1e-9) {
            t.push_back(seg.time_s[k]);
            v.push_back(std::max(0.0, seg.speed_mps[k]));  // GNSS speeds can dip a hair below 0
        }
    return LeadProfile(t, v, d.source_path + " vehicle " + id);
}

/// Keeps every tick's gaps.
class GapRecorder final : public MetricsSink {
public:
    void record(double t_s, std::span<const VehicleSample> samples) override {
        t.push_back(t_s);
        for (const auto& s : samples) gaps.push_back(s.gap_m.value_or(std::numeric_limits<double>::quiet_NaN()));
        n = samples.size();
    }
    double gap_at(std::size_t vehicle, double t_s) const {
        const double dt = t[1] - t[0];
        const double pos = t_s / dt;
        const std::size_t k = std::min(static_cast<std::size_t>(std::max(0.0, pos)), t.size() - 2);
        const double w = std::clamp(pos - static_cast<double>(k), 0.0, 1.0);
        return (1 - w) * gaps[k * n + vehicle] + w * gaps[(k + 1) * n + vehicle];
    }
    std::vector<double> t, gaps;
    std::size_t n = 0;
};

struct EngineRun {
    std::vector<double> rmse_m;  // per vehicle (NaN for v1)
    long long collisions = 0;
    double dt_s = 0;
};

/// The platoon of `sopt` started from the data's measured speeds and gaps at the window start (the
/// front vehicle kept in place), on a road long enough for the lead, for the window's duration.
ScenarioSpec measured_platoon(const data::Dataset& d, const std::vector<std::string>& chain, const Interval& w,
                              const ScenarioOptions& sopt, const std::string& file) {
    ScenarioSpec s = ScenarioRegistry::instance().create("platoon", sopt);
    for (std::size_t i = 0; i < s.size(); ++i) {
        const auto& seg = segment_at(d, chain[i], w.begin_s);
        s.vehicles[i].speed_mps = std::max(0.0, sample(seg, seg.speed_mps, w.begin_s));
        if (i == 0) continue;
        const double gap = sample(seg, seg.gap_m, w.begin_s);
        if (!(gap > 0.1)) throw InputError(file + ": vehicle " + chain[i] + " starts with gap " + std::to_string(gap) + " m");
        s.vehicles[i].position_m = s.vehicles[i - 1].position_m - s.vehicles[i - 1].length_m - gap;
    }
    const double shift = 10.0 + s.vehicles.back().length_m - s.vehicles.back().position_m;
    for (auto& v : s.vehicles) v.position_m += shift;
    s.road_length_m = s.vehicles.front().position_m + sopt.lead_profile->distance_m() + 500.0;
    s.duration_s = w.end_s - w.begin_s;
    return s;
}

/// RMSE [m] of the simulated gap of vehicle `slot` against its measured gap `seg` over the window.
double spacing_rmse_m(const data::TrajectorySegment& seg, const Interval& w, const GapRecorder& rec, std::size_t slot) {
    double sum2 = 0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < seg.size(); ++k) {
        const double t = seg.time_s[k];
        if (t < w.begin_s - 1e-9 || t > w.end_s + 1e-9 || std::isnan(seg.gap_m[k])) continue;
        const double e = rec.gap_at(slot, t - w.begin_s) - seg.gap_m[k];
        sum2 += e * e;
        ++n;
    }
    return std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(n, 1)));
}

/// validation.md's introduction and table header, validation.csv's header.
void write_table_heads(std::ostream& md, std::ostream& csv, const std::string& file, const std::vector<std::string>& chain,
                       const Interval& w) {
    const int vehicles = static_cast<int>(chain.size());
    md << "# Calibrated humans in the engines: " << file << "\n\nPlatoon v1..v" << vehicles << " = data vehicles";
    for (std::size_t i = 0; i < chain.size(); ++i) md << (i ? ", " : " ") << chain[i];
    md << "; v1 and v2 replay their measured speeds; v3.. are IDM humans started from their measured speeds and "
          "gaps at t = " << w.begin_s << " s (data clock), compared over [" << w.begin_s << ", " << w.end_s
       << "] s (" << (w.end_s - w.begin_s) << " s). Spacing RMSE (m), closed loop.\n\n";
    csv << "engine,humans,vehicle,data_vehicle,spacing_rmse_m,collisions\n";
    md << "| engine | humans |";
    for (int i = 3; i <= vehicles; ++i) md << " v" << i << " |";
    md << " collisions |\n|---|---|";
    for (int i = 3; i <= vehicles; ++i) md << "---|";
    md << "---|\n";
}

/// The "calibrated" rows must be the file's: every follower v3..v<vehicles> has its own row, a
/// driver (d1, ...) or a '*' row, and every v row is a vehicle of the platoon (a break-it review: a
/// file with only a v9 row gave a "calibrated" row equal to the default IDM's, exit 0). Throws
/// InputError naming the file.
void check_rows_drive_the_platoon(const std::string& path, const ScenarioOptions& calibrated, int vehicles) {
    for (const auto& [id, p] : calibrated.idm_by_vehicle) {
        int k = 0;
        if (id.size() < 2 || id[0] != 'v' || (k = std::atoi(id.c_str() + 1)) < 1 || k > vehicles ||
            id != "v" + std::to_string(k))
            throw InputError("--idm-params " + path + ": vehicle '" + id + "' is not in the " + std::to_string(vehicles) +
                             "-vehicle platoon");
    }
    if (!calibrated.default_idm_source.empty() || !calibrated.driver_idm.empty()) return;
    for (int k = 3; k <= vehicles; ++k)
        if (!calibrated.idm_by_vehicle.count("v" + std::to_string(k)))
            throw InputError("--idm-params " + path + ": no row for v" + std::to_string(k) +
                             " and no '*' row: it would drive as the default IDM, not a calibrated one");
}

/// --out checked before the runs (issue 13 F19, point 5: an --out that cannot be a folder was an
/// internal error, exit 1, after every simulation had run), made only when the tables are written
/// (write_out): bad input, an interrupt or a failed run leave no folder (a review: SIGINT during the
/// runs left an empty one). Its parent must exist, as for calibrate's and data's outputs (--out
/// /nonexist/o made /nonexist).
void check_out(const std::string& out) {
    std::error_code ec;
    if (fs::exists(out, ec)) {
        if (!fs::is_directory(out, ec)) throw OutputError("--out: " + out + " exists and is not a folder");
        check_output_files({{"--out", (fs::path(out) / "validation.md").string()},
                            {"--out", (fs::path(out) / "validation.csv").string()}});
    } else {
        fs::path path = fs::absolute(out).lexically_normal();
        if (!path.has_filename()) path = path.parent_path();  // "DIR/" (its parent was DIR itself)
        const fs::path parent = path.parent_path();
        if (!fs::is_directory(parent, ec))
            throw OutputError("--out: " + out + ": the folder " + parent.string() + " does not exist");
        if (access(parent.c_str(), W_OK) != 0)
            throw OutputError("--out: cannot create the folder " + out + ": " + parent.string() + " is not writable");
    }
}

/// Makes --out (check_out) and writes the tables into it.
void write_out(const std::string& out, const std::string& md, const std::string& csv) {
    std::error_code ec;
    if (!fs::create_directory(out, ec) && ec) throw OutputError("--out: cannot create the folder " + out + ": " + ec.message());
    write_file_atomically((fs::path(out) / "validation.md").string(), md);
    write_file_atomically((fs::path(out) / "validation.csv").string(), csv);
}

int validate_main(const std::vector<std::string>& args) {
    const InterruptScope interrupts;  // one for all its runs: an interrupt stops the rest too (common/signals.h)
    std::string file, params, out, engines = "sumo,euler";
    int vehicles = 5;
    po::options_description desc("learn2drive validate options");
    desc.add_options()("help,h", "show this help")(
        "file", po::value(&file)->default_value(data_path("openacc-zalazone/handling_part22.csv")),
        "trajectory file (OpenACC or ARED layout)")(
        "idm-params", po::value(&params)->default_value(data_path("idm_params/openacc_part22.csv")),
        "calibrated IDM parameter CSV")("vehicles", po::value(&vehicles)->default_value(vehicles), "platoon size")(
        "engines", po::value(&engines)->default_value(engines), "engines, comma separated")(
        "out", po::value(&out)->default_value(""), "write validation.csv and validation.md here");
    po::variables_map vm;
    {
        if (!parse_subcommand_options(args, desc, "usage: learn2drive validate [options]", vm)) return kExitOk;
        if (vehicles < 3) throw InputError("--vehicles: needs at least 3 (lead, replayed v2, one follower)");
        const std::vector<std::string> engine_list = parse_list<std::string>(engines, "engines");
        for (const std::string& e : engine_list)
            if (e != "sumo" && e != "euler") throw InputError("--engines: '" + e + "' is not sumo or euler");

        const data::Dataset d = data::load_dataset(file);
        const auto chain = data::platoon_chain(d, "", static_cast<std::size_t>(vehicles));
        const Interval w = common_window(d, chain);
        const auto lead = std::make_shared<const LeadProfile>(profile_of(d, chain[0], w));
        const auto second = std::make_shared<const LeadProfile>(profile_of(d, chain[1], w));

        ScenarioOptions calibrated;
        load_idm_params_file(params, calibrated);
        check_rows_drive_the_platoon(params, calibrated, vehicles);
        ScenarioOptions defaults;  // the default IDM for every human, for comparison
        if (!out.empty()) check_out(out);  // after every input is read

        std::ostringstream md, csv;
        write_table_heads(md, csv, file, chain, w);

        const TempPath work_dir(make_scratch_dir(temp_folder(), "l2d-validate-"));
        const fs::path& work = work_dir.path();
        // Progress on stderr, a line per run (issue 13 F23: it printed nothing until the end).
        const std::size_t total_runs = 2 * engine_list.size();
        std::size_t done_runs = 0;
        for (const auto& engine_name : engine_list)
            for (const auto& [label, sopt_base] : {std::pair<std::string, const ScenarioOptions*>{"calibrated", &calibrated},
                                                  {"default IDM", &defaults}}) {
                const auto run_started = std::chrono::steady_clock::now();
                ScenarioOptions sopt = *sopt_base;
                sopt.lead_profile = lead;
                sopt.replay_profiles = {second};
                sopt.vehicles = vehicles;
                sopt.av_positions_given = true;  // no AV
                sopt.replay_positions = {2};
                const ScenarioSpec s = measured_platoon(d, chain, w, sopt, file);

                RunSpec spec;
                spec.scenario = s;
                spec.engine = engine_name;
                spec.engine_options.work_dir = work.string();
                spec.print = false;
                GapRecorder rec;
                spec.extra_sinks = [&rec](const VehicleTable&, double) { return std::vector<MetricsSink*>{&rec}; };
                const CoSimResult r = run(std::move(spec)).loop;
                md << "| " << engine_name << " (dt " << r.dt_s << " s) | " << label << " |";
                for (std::size_t i = 2; i < s.size(); ++i) {
                    const double rmse = spacing_rmse_m(segment_at(d, chain[i], w.begin_s), w, rec, i);
                    md << ' ' << format_fixed(rmse, 2) << " |";
                    csv << engine_name << ',' << label << ",v" << (i + 1) << ',' << chain[i] << ',' << format_number(rmse) << ','
                        << r.collisions[i] << '\n';
                }
                md << ' ' << r.total_collisions() << " |\n";
                std::cerr << "validate: " << ++done_runs << '/' << total_runs << ' ' << engine_name << ", " << label << ": "
                          << format_fixed(r.ticks * r.dt_s, 1) << " s simulated in "
                          << format_fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - run_started).count(), 1)
                          << " s\n";
            }
        std::cout << md.str();
        if (!out.empty()) write_out(out, md.str(), csv.str());
        return kExitOk;
    }
}

const CommandRegistrar registrar("validate", "calibrated IDM humans against the measured platoon, in both engines",
                                 validate_main);

}  // namespace
}  // namespace l2d::cli
