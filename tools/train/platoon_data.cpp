#include "tools/train/platoon_data.h"

#include "bridge/scenario.h"
#include "common/error.h"
#include "common/csv.h"
#include "tools/data/data_error.h"
#include "tools/data/differentiator.h"
#include "tools/data/load_dataset.h"
#include "tools/data/platoon_roles.h"
#include "tools/data/resample.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

namespace l2d::train {

namespace {

constexpr double kMinRun_s = 5.0;

std::vector<double> resampled(const std::vector<double>& y, double dt0, double dt, std::size_t n) {
    std::vector<double> out(n);
    for (std::size_t j = 0; j < n; ++j) out[j] = data::interpolate_uniform(y, 0.0, dt0, static_cast<double>(j) * dt);
    return out;
}

PlatoonRun slice(const PlatoonRun& r, std::size_t b, std::size_t e) {
    PlatoonRun s;
    s.source = r.source;
    s.dt_s = r.dt_s;
    s.t0_s = r.t0_s + static_cast<double>(b) * r.dt_s;
    const auto cut = [&](const std::vector<double>& v) { return std::vector<double>(v.begin() + b, v.begin() + e); };
    s.lead_speed_mps = cut(r.lead_speed_mps);
    s.av_gap_m = cut(r.av_gap_m);
    s.av_speed_mps = cut(r.av_speed_mps);
    s.av_accel_mps2 = cut(r.av_accel_mps2);
    return s;
}

/// Leader speed by grid index (round((t - t_ref)/dt0)) over all of the leader's segments.
std::map<long, double> speed_by_index(const data::VehicleTrajectory& v, double t_ref, double dt0) {
    std::map<long, double> out;
    for (const auto& seg : v.segments)
        for (std::size_t i = 0; i < seg.size(); ++i) out[std::lround((seg.time_s[i] - t_ref) / dt0)] = seg.speed_mps[i];
    return out;
}

/// The runs of `follower` behind each of its leaders, resampled to dt_s.
std::vector<PlatoonRun> runs_of(const data::Dataset& ds, const data::VehicleTrajectory& follower, double dt_s) {
    const double dt0 = ds.dt_s;
    const std::string file = std::filesystem::path(ds.source_path).filename().string();
    std::vector<PlatoonRun> out;
    for (const auto& seg : follower.segments) {
        if (seg.leader_id.empty() || seg.size() < 2) continue;
        const double t_ref = seg.t_begin_s();
        const auto lead = speed_by_index(ds.at(seg.leader_id), t_ref, dt0);
        std::vector<double> vl, v, s;
        const auto flush = [&] {
            if (static_cast<double>(v.size()) * dt0 >= kMinRun_s) {
                const std::size_t n = static_cast<std::size_t>(std::floor((v.size() - 1) * dt0 / dt_s + 1e-9)) + 1;
                PlatoonRun r;
                r.source = file + " " + follower.vehicle_id + " behind " + seg.leader_id;
                r.dt_s = dt_s;
                r.t0_s = t_ref;
                r.lead_speed_mps = resampled(vl, dt0, dt_s, n);
                r.av_speed_mps = resampled(v, dt0, dt_s, n);
                r.av_gap_m = resampled(s, dt0, dt_s, n);
                r.av_accel_mps2 = data::smoothed_derivative(r.av_speed_mps, dt_s);
                out.push_back(std::move(r));
            }
            vl.clear();
            v.clear();
            s.clear();
        };
        for (std::size_t i = 0; i < seg.size(); ++i) {
            const auto it = lead.find(std::lround((seg.time_s[i] - t_ref) / dt0));
            if (it == lead.end() || !std::isfinite(seg.gap_m[i]) || !std::isfinite(it->second)) {
                flush();
                continue;
            }
            vl.push_back(it->second);
            v.push_back(seg.speed_mps[i]);
            s.push_back(seg.gap_m[i]);
        }
        flush();
    }
    return out;
}

/// Chronological 70/15/15 split of one file's runs (OpenACC).
void split_chronologically(const std::vector<PlatoonRun>& runs, double dt_s, PlatoonData& d) {
    const double t_first = runs.front().t0_s;
    double t_last = t_first;
    for (const auto& r : runs) t_last = std::max(t_last, r.t0_s + static_cast<double>(r.size() - 1) * dt_s);
    const double cut1 = t_first + 0.70 * (t_last - t_first);
    const double cut2 = t_first + 0.85 * (t_last - t_first);
    const std::size_t min_n = static_cast<std::size_t>(kMinRun_s / dt_s);
    for (const auto& r : runs) {
        std::size_t b = 0;
        const auto emit = [&](std::size_t e, std::vector<PlatoonRun>& to) {
            if (e > b && e - b >= min_n) to.push_back(slice(r, b, e));
            b = std::max(b, e);
        };
        const auto index_of = [&](double t) {
            const double k = std::ceil((t - r.t0_s) / dt_s);
            return static_cast<std::size_t>(std::clamp(k, 0.0, static_cast<double>(r.size())));
        };
        emit(index_of(cut1), d.train);
        emit(index_of(cut2), d.validation);
        emit(r.size(), d.test);
    }
}

/// The split file's rows: (file path, split).
std::vector<std::pair<std::string, std::string>> read_split(const std::string& path) {
    CsvReader in(path);
    std::vector<std::string> row;
    if (!in.next(row, true)) throw data::DataError(path + ": empty split file");
    const std::size_t file_col = in.column(row, "file", "split file header");
    const std::size_t split_col = in.column(row, "split", "split file header");
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    std::vector<std::pair<std::string, std::string>> out;
    while (in.next(row, true)) {
        if (row.size() <= std::max(file_col, split_col))
            throw data::DataError::at(path, in.line(), "expected file,session,split");
        const std::string& split = row[split_col];
        if (split != "train" && split != "validation" && split != "test")
            throw data::DataError::at(path, in.line(), "split must be train, validation or test, found '" + split + "'");
        out.emplace_back((dir / row[file_col]).string(), split);
    }
    if (out.empty()) throw data::DataError(path + ": no rows");
    return out;
}

std::size_t total_ticks(const std::vector<PlatoonRun>& runs) {
    std::size_t n = 0;
    for (const auto& r : runs) n += r.size();
    return n;
}

}  // namespace

std::vector<PlatoonRun> following_runs(const std::string& path, double dt_s) {
    const data::Dataset ds = data::load_dataset(path, "auto");
    if (const auto* ego = ds.find("ego")) return runs_of(ds, *ego, dt_s);
    const std::vector<std::string> chain = data::platoon_chain(ds, "", 2);
    return runs_of(ds, ds.at(chain[1]), dt_s);
}

PlatoonData load_training_data(const TrainingDataSpec& spec) {
    PlatoonData d;
    ScenarioOptions idm;
    if (!spec.human_idm_path.empty()) {
        load_idm_params_file(spec.human_idm_path, idm);
        if (!idm.driver_idm.empty())
            throw InputError(idm.driver_idm_source + ": --human-idm takes the '*' row only; driver rows (d1, d2, ...) "
                             "are for --follower-idm");
        d.follower_source = d.label_source = spec.human_idm_path + " ('*' row)";
    } else {
        d.follower_source = d.label_source = "IdmParams defaults (no calibrated file)";
    }
    d.label_idm = idm.default_idm;
    d.feature_idm = idm.default_idm;
    d.follower_idm.assign(static_cast<std::size_t>(std::max(spec.followers, 0)), idm.default_idm);
    if (!spec.follower_idm_path.empty()) {
        ScenarioOptions fol;  // InputError names the file and line
        load_idm_params_file(spec.follower_idm_path, fol);
        std::string rows;
        for (std::size_t k = 0; k < d.follower_idm.size(); ++k) {
            const std::string id = "v" + std::to_string(k + 3);
            // As the platoon scenario: its own row, else driver k mod N of the population, else '*'.
            const VehicleIdmChoice choice = scenario_vehicle_idm_choice(fol, id, k);
            d.follower_idm[k] = choice.params;
            rows += (k ? ", " : "") + (choice.row == "*" ? std::string("'*'") : choice.row);
        }
        for (const auto& [id, p] : fol.idm_by_vehicle) {
            const int k = std::stoi(id.substr(1)) - 3;
            if (k < 0 || k >= static_cast<int>(d.follower_idm.size()))
                throw InputError(spec.follower_idm_path + ": vehicle '" + id + "' is no follower of a " +
                                 std::to_string(d.follower_idm.size()) + "-follower rollout (v3-v" +
                                 std::to_string(d.follower_idm.size() + 2) + ")");
        }
        d.follower_source = spec.follower_idm_path + " (followers v3-v" + std::to_string(d.follower_idm.size() + 2) +
                            ": rows " + rows + ")";
    }
    for (const auto& file : spec.openacc_files) {
        const std::vector<PlatoonRun> runs = following_runs(file, spec.dt_s);
        if (runs.empty()) throw data::DataError(file + ": no stretch where the AV-role human follows its leader");
        split_chronologically(runs, spec.dt_s, d);
    }
    const std::size_t openacc_ticks = total_ticks(d.train) + total_ticks(d.validation) + total_ticks(d.test);
    std::size_t drives = 0;
    if (!spec.circles_split_csv.empty()) {
        for (const auto& [file, split] : read_split(spec.circles_split_csv)) {
            auto runs = following_runs(file, spec.dt_s);
            auto& to = split == "train" ? d.train : split == "validation" ? d.validation : d.test;
            for (auto& r : runs) to.push_back(std::move(r));
            ++drives;
        }
    }
    const std::size_t all = total_ticks(d.train) + total_ticks(d.validation) + total_ticks(d.test);
    d.describe = std::to_string(spec.openacc_files.size()) + " OpenACC files (" +
                 std::to_string(static_cast<long>(openacc_ticks * spec.dt_s)) + " s of following, 70/15/15 % per file)";
    if (drives)
        d.describe += " + " + std::to_string(drives) + " CIRCLES I-24 drives (" +
                      std::to_string(static_cast<long>((all - openacc_ticks) * spec.dt_s)) + " s, split by drive: " +
                      spec.circles_split_csv + ")";
    return d;
}

}  // namespace l2d::train
