// IDM calibration of one human follower against its measured car-following records: minimise
// the open-loop spacing RMSE (open_loop.h) over (v0, a_max, b, s0, tau, delta).
//   1. Grid search, the seed paper's method: `grid_points` values per parameter, evenly spaced
//      over the bounds below (7 per axis = 117,649 sets), evaluated on `threads` std::threads.
//   2. Local refinement: Nelder-Mead (reflection 1, expansion 2, contraction 0.5, shrink 0.5)
//      in the box scaled to [0,1]^6, points projected onto the box, started from each of the
//      `refine_starts` best grid points with an initial step of half a grid spacing; stops after
//      `refine_max_evaluations` evaluations or when the simplex's RMSE spread is below 1e-9 m.
// Deterministic: no random numbers; grid ties are broken by grid index, so the result does not
// depend on the thread count.
#pragma once

#include "controller/idm.h"
#include "tools/data/following_record.h"

#include <cstddef>
#include <vector>

namespace l2d::data {

struct ParamRange {
    double lo;
    double hi;
};

/// Search bounds. They cover the paper's table (v0 5, b 0.5-3, s0 3, tau 1.5, delta 2.8-5) and
/// the usual human ranges; speeds in the shipped data stay below 21 m/s.
struct IdmBounds {
    ParamRange v0_mps{5.0, 30.0};
    ParamRange a_max_mps2{0.3, 3.0};
    ParamRange b_mps2{0.5, 3.0};
    ParamRange s0_m{0.5, 5.0};
    ParamRange tau_s{0.3, 2.5};
    ParamRange delta{1.0, 6.0};
};

/// Upper bounds of the options: thread count (far above any machine this runs on; a larger
/// request is a typo, and the system would refuse the threads), grid points per parameter
/// (12^6 = 2,985,984 sets, ~140 MB of parameter sets).
inline constexpr unsigned kMaxCalibrationThreads = 1024;
inline constexpr std::size_t kMaxGridPointsPerParameter = 12;

struct CalibrationOptions {
    IdmBounds bounds;
    std::size_t grid_points = 7;  ///< per parameter, [2, kMaxGridPointsPerParameter]
    unsigned threads = 2;         ///< [1, kMaxCalibrationThreads]
    std::size_t refine_starts = 3;
    std::size_t refine_max_evaluations = 1500;  ///< per start
};

struct CalibrationResult {
    IdmParams params;
    double rmse_m = 0.0;             ///< open-loop spacing RMSE on the records fitted
    double grid_best_rmse_m = 0.0;   ///< best grid point's RMSE, before refinement
    std::size_t grid_evaluations = 0;
    std::size_t refine_evaluations = 0;
    double grid_seconds = 0.0;       ///< wall-clock time of the grid search
};

/// All grid points (row-major over v0, a_max, b, s0, tau, delta).
std::vector<IdmParams> parameter_grid(const IdmBounds& bounds, std::size_t points_per_axis);

/// Open-loop spacing RMSE [m] of every parameter set, split over `threads` threads.
std::vector<double> evaluate_spacing_rmse(const std::vector<IdmParams>& sets,
                                          const std::vector<FollowingRecord>& records, unsigned threads);

/// Throws DataError when there are no records or the options are invalid, InternalError when the
/// system refuses the threads, Interrupted (common/signals.h) on SIGINT/SIGTERM/SIGHUP.
CalibrationResult calibrate_idm(const std::vector<FollowingRecord>& records, const CalibrationOptions& options);

}  // namespace l2d::data
