#include "tools/data/idm_calibration.h"

#include "tools/data/data_error.h"
#include "tools/data/open_loop.h"

#include "common/signals.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <atomic>
#include <numeric>
#include <system_error>
#include <thread>

namespace l2d::data {

namespace {
constexpr std::size_t kDim = 6;
using Point = std::array<double, kDim>;  // parameters scaled to [0, 1]

std::array<ParamRange, kDim> ranges(const IdmBounds& b) {
    return {b.v0_mps, b.a_max_mps2, b.b_mps2, b.s0_m, b.tau_s, b.delta};
}

IdmParams to_params(const IdmBounds& bounds, const Point& u) {
    const auto r = ranges(bounds);
    std::array<double, kDim> x{};
    for (std::size_t d = 0; d < kDim; ++d) x[d] = r[d].lo + std::clamp(u[d], 0.0, 1.0) * (r[d].hi - r[d].lo);
    return IdmParams{x[0], x[1], x[2], x[3], x[4], x[5]};
}

Point to_unit(const IdmBounds& bounds, const IdmParams& p) {
    const auto r = ranges(bounds);
    const std::array<double, kDim> x{p.v0_mps, p.a_max_mps2, p.b_mps2, p.s0_m, p.tau_s, p.delta};
    Point u{};
    for (std::size_t d = 0; d < kDim; ++d) u[d] = (x[d] - r[d].lo) / (r[d].hi - r[d].lo);
    return u;
}

Point clamp_unit(Point u) {
    for (auto& x : u) x = std::clamp(x, 0.0, 1.0);
    return u;
}

struct Vertex {
    Point u;
    double f;
};

/// Nelder-Mead on the unit box; returns the best vertex, adds the evaluations done to *count.
Vertex nelder_mead(const IdmBounds& bounds, const std::vector<FollowingRecord>& records, const Point& start,
                   double step, std::size_t max_evaluations, std::size_t* count) {
    auto f = [&](const Point& u) {
        ++*count;
        return open_loop_spacing_error(to_params(bounds, u), records).rmse_m();
    };
    const std::size_t budget_end = *count + max_evaluations;
    std::vector<Vertex> s;
    s.push_back({start, f(start)});
    for (std::size_t d = 0; d < kDim; ++d) {
        Point u = start;
        u[d] += (u[d] + step <= 1.0) ? step : -step;
        s.push_back({u, f(u)});
    }
    auto by_f = [](const Vertex& a, const Vertex& b) { return a.f < b.f; };
    while (*count < budget_end) {
        throw_if_interrupted();
        std::sort(s.begin(), s.end(), by_f);
        if (s.back().f - s.front().f < 1e-9) break;
        Point centroid{};
        for (std::size_t k = 0; k < kDim; ++k)
            for (std::size_t d = 0; d < kDim; ++d) centroid[d] += s[k].u[d] / static_cast<double>(kDim);
        auto along = [&](double t) {
            Point u{};
            for (std::size_t d = 0; d < kDim; ++d) u[d] = centroid[d] + t * (s.back().u[d] - centroid[d]);
            return clamp_unit(u);
        };
        const Vertex reflected{along(-1.0), 0.0};
        const double fr = f(reflected.u);
        if (fr < s.front().f) {
            const Point ue = along(-2.0);
            const double fe = f(ue);
            s.back() = fe < fr ? Vertex{ue, fe} : Vertex{reflected.u, fr};
        } else if (fr < s[kDim - 1].f) {
            s.back() = {reflected.u, fr};
        } else {
            const Point uc = fr < s.back().f ? along(-0.5) : along(0.5);
            const double fc = f(uc);
            if (fc < std::min(fr, s.back().f)) {
                s.back() = {uc, fc};
            } else {
                for (std::size_t k = 1; k <= kDim; ++k) {
                    for (std::size_t d = 0; d < kDim; ++d) s[k].u[d] = s[0].u[d] + 0.5 * (s[k].u[d] - s[0].u[d]);
                    s[k].f = f(s[k].u);
                }
            }
        }
    }
    return *std::min_element(s.begin(), s.end(), by_f);
}
}  // namespace

std::vector<IdmParams> parameter_grid(const IdmBounds& bounds, std::size_t points) {
    if (points < 2) throw DataError("calibration: grid needs at least 2 points per parameter");
    if (points > kMaxGridPointsPerParameter)
        throw DataError("calibration: grid points per parameter must be at most " + std::to_string(kMaxGridPointsPerParameter) +
                        " (" + std::to_string(kMaxGridPointsPerParameter) + "^6 sets)");
    std::vector<double> axis(points);
    for (std::size_t i = 0; i < points; ++i) axis[i] = static_cast<double>(i) / static_cast<double>(points - 1);
    std::vector<IdmParams> sets;
    std::size_t total = 1;
    for (std::size_t d = 0; d < kDim; ++d) total *= points;
    sets.reserve(total);
    for (std::size_t n = 0; n < total; ++n) {
        Point u{};
        std::size_t rest = n;
        for (std::size_t d = kDim; d-- > 0;) {
            u[d] = axis[rest % points];
            rest /= points;
        }
        sets.push_back(to_params(bounds, u));
    }
    return sets;
}

std::vector<double> evaluate_spacing_rmse(const std::vector<IdmParams>& sets,
                                          const std::vector<FollowingRecord>& records, unsigned threads) {
    if (threads > kMaxCalibrationThreads)
        throw DataError("calibration: threads must be at most " + std::to_string(kMaxCalibrationThreads));
    std::vector<double> rmse(sets.size());
    const unsigned n_threads = std::max(1u, threads);
    std::atomic<bool> stop{false};
    auto work = [&](unsigned t) {
        // Interleaved so both threads get the same mix of cheap and expensive (colliding) sets.
        for (std::size_t i = t; i < sets.size() && !stop.load(std::memory_order_relaxed); i += n_threads) {
            if (interrupt_signal()) return;
            rmse[i] = open_loop_spacing_error(sets[i], records).rmse_m();
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(n_threads);
    try {
        for (unsigned t = 1; t < n_threads; ++t) pool.emplace_back(work, t);
    } catch (const std::system_error& e) {
        // The system refused a thread (limits): stop and join the started ones before reporting,
        // instead of std::terminate on joinable threads.
        stop = true;
        for (auto& th : pool) th.join();
        throw InternalError("calibration: cannot start " + std::to_string(n_threads) + " threads (started " +
                            std::to_string(pool.size() + 1) + "): " + e.what());
    }
    work(0);
    for (auto& th : pool) th.join();
    throw_if_interrupted();
    return rmse;
}

CalibrationResult calibrate_idm(const std::vector<FollowingRecord>& records, const CalibrationOptions& opt) {
    if (records.empty()) throw DataError("calibration: no car-following records to fit");
    if (opt.threads < 1 || opt.threads > kMaxCalibrationThreads)
        throw DataError("calibration: threads must be in [1, " + std::to_string(kMaxCalibrationThreads) + "]");
    CalibrationResult result;
    const auto t_start = std::chrono::steady_clock::now();
    const auto grid = parameter_grid(opt.bounds, opt.grid_points);
    const auto rmse = evaluate_spacing_rmse(grid, records, opt.threads);
    result.grid_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    result.grid_evaluations = grid.size();

    std::vector<std::size_t> order(grid.size());
    std::iota(order.begin(), order.end(), 0);
    const std::size_t starts = std::min(std::max<std::size_t>(1, opt.refine_starts), order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<long>(starts), order.end(),
                      [&](std::size_t a, std::size_t b) { return rmse[a] < rmse[b] || (rmse[a] == rmse[b] && a < b); });
    result.grid_best_rmse_m = rmse[order[0]];
    result.params = grid[order[0]];
    result.rmse_m = rmse[order[0]];

    const double step = 0.5 / static_cast<double>(opt.grid_points - 1);
    for (std::size_t k = 0; k < starts; ++k) {
        const Vertex best = nelder_mead(opt.bounds, records, to_unit(opt.bounds, grid[order[k]]), step,
                                        opt.refine_max_evaluations, &result.refine_evaluations);
        if (best.f < result.rmse_m) {
            result.rmse_m = best.f;
            result.params = to_params(opt.bounds, best.u);
        }
    }
    return result;
}

}  // namespace l2d::data
