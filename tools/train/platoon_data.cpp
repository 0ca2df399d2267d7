#include "tools/train/platoon_data.h"

#include "bridge/scenario.h"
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

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinPiece_s = 5.0;

/// One vehicle's samples on the file's grid: index round((t - t_ref) / dt0) -> speed, gap.
struct Grid {
    std::map<long, std::pair<double, double>> at;
};

Grid grid_of(const data::VehicleTrajectory& vehicle, const std::string& leader_id, double t_ref,
             double dt0) {
    Grid g;
    for (const auto& seg : vehicle.segments) {
        if (seg.leader_id != leader_id) continue;
        for (std::size_t i = 0; i < seg.size(); ++i) {
            const long k = std::lround((seg.time_s[i] - t_ref) / dt0);
            g.at[k] = {seg.speed_mps[i], seg.gap_m.empty() ? kNaN : seg.gap_m[i]};
        }
    }
    return g;
}

std::vector<double> resampled(const std::vector<double>& y, double dt0, double dt, std::size_t n) {
    std::vector<double> out(n);
    for (std::size_t j = 0; j < n; ++j) out[j] = data::interpolate_uniform(y, 0.0, dt0, j * dt);
    return out;
}

PlatoonRun slice(const PlatoonRun& r, std::size_t b, std::size_t e) {
    PlatoonRun s;
    s.source = r.source;
    s.dt_s = r.dt_s;
    s.t0_s = r.t0_s + b * r.dt_s;
    const auto cut = [&](const std::vector<double>& v) {
        return std::vector<double>(v.begin() + b, v.begin() + e);
    };
    s.lead_speed_mps = cut(r.lead_speed_mps);
    s.av_gap_m = cut(r.av_gap_m);
    s.av_speed_mps = cut(r.av_speed_mps);
    s.av_accel_mps2 = cut(r.av_accel_mps2);
    for (const auto& f : r.follower_gap_m) s.follower_gap_m.push_back(cut(f));
    for (const auto& f : r.follower_speed_mps) s.follower_speed_mps.push_back(cut(f));
    return s;
}

std::vector<PlatoonRun> stretches_of(const std::string& path, double dt_s, int followers) {
    const data::Dataset ds = data::load_dataset(path, "openacc");
    const std::size_t n_chain = static_cast<std::size_t>(followers) + 2;
    const std::vector<std::string> chain = data::platoon_chain(ds, "", n_chain);
    const double dt0 = ds.dt_s;
    double t_ref = std::numeric_limits<double>::infinity();
    for (const auto& id : chain)
        for (const auto& seg : ds.at(id).segments) t_ref = std::min(t_ref, seg.t_begin_s());
    std::vector<Grid> grids;
    for (std::size_t c = 0; c < n_chain; ++c) {
        if (c == 0) {
            // The lead's own leader (if any) does not matter: take all its samples.
            Grid g;
            for (const auto& seg : ds.at(chain[0]).segments)
                for (std::size_t i = 0; i < seg.size(); ++i)
                    g.at[std::lround((seg.time_s[i] - t_ref) / dt0)] = {seg.speed_mps[i], kNaN};
            grids.push_back(std::move(g));
        } else {
            grids.push_back(grid_of(ds.at(chain[c]), chain[c - 1], t_ref, dt0));
        }
    }
    std::string name = std::filesystem::path(path).filename().string() + " vehicles";
    for (const auto& id : chain) name += " " + id;

    std::vector<PlatoonRun> out;
    std::vector<long> run;
    const auto flush = [&] {
        const std::size_t n0 = run.size();
        if (n0 * dt0 >= kMinPiece_s) {
            const std::size_t n = static_cast<std::size_t>(std::floor((n0 - 1) * dt0 / dt_s + 1e-9)) + 1;
            std::vector<std::vector<double>> speed(n_chain), gap(n_chain);
            for (long k : run)
                for (std::size_t c = 0; c < n_chain; ++c) {
                    speed[c].push_back(grids[c].at.at(k).first);
                    gap[c].push_back(grids[c].at.at(k).second);
                }
            PlatoonRun r;
            r.source = name;
            r.dt_s = dt_s;
            r.t0_s = t_ref + run.front() * dt0;
            r.lead_speed_mps = resampled(speed[0], dt0, dt_s, n);
            r.av_speed_mps = resampled(speed[1], dt0, dt_s, n);
            r.av_gap_m = resampled(gap[1], dt0, dt_s, n);
            r.av_accel_mps2 = data::smoothed_derivative(r.av_speed_mps, dt_s);
            for (std::size_t c = 2; c < n_chain; ++c) {
                r.follower_speed_mps.push_back(resampled(speed[c], dt0, dt_s, n));
                r.follower_gap_m.push_back(resampled(gap[c], dt0, dt_s, n));
            }
            out.push_back(std::move(r));
        }
        run.clear();
    };
    for (const auto& [k, sample] : grids[0].at) {
        bool all = true;
        for (std::size_t c = 1; c < n_chain && all; ++c) {
            const auto it = grids[c].at.find(k);
            all = it != grids[c].at.end() && std::isfinite(it->second.second);
        }
        if (!all || (!run.empty() && k != run.back() + 1)) flush();
        if (all) run.push_back(k);
    }
    flush();
    return out;
}

}  // namespace

PlatoonData load_platoon_data(const std::vector<std::string>& files, double dt_s, int followers,
                              const std::string& idm_params_path) {
    if (files.empty()) throw data::DataError("no training data files given");
    PlatoonData d;
    ScenarioOptions idm;
    if (!idm_params_path.empty()) {
        load_idm_params_file(idm_params_path, idm);
        d.idm_source = idm_params_path;
    } else {
        d.idm_source = "IdmParams defaults (no calibrated file)";
    }
    {
        const auto it = idm.idm_by_vehicle.find("v2");
        d.av_idm = it != idm.idm_by_vehicle.end() ? it->second : idm.default_idm;
    }
    for (int f = 0; f < followers; ++f) {
        const auto it = idm.idm_by_vehicle.find("v" + std::to_string(f + 3));
        d.follower_idm.push_back(it != idm.idm_by_vehicle.end() ? it->second : idm.default_idm);
    }
    const std::size_t min_n = static_cast<std::size_t>(kMinPiece_s / dt_s);
    for (const auto& file : files) {
        const std::vector<PlatoonRun> runs = stretches_of(file, dt_s, followers);
        if (runs.empty()) throw data::DataError(file + ": no stretch where the whole platoon has data");
        const double t_first = runs.front().t0_s;
        const double t_last = runs.back().t0_s + (runs.back().size() - 1) * dt_s;
        const double cut1 = t_first + 0.70 * (t_last - t_first);
        const double cut2 = t_first + 0.85 * (t_last - t_first);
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
    return d;
}

}  // namespace l2d::train
