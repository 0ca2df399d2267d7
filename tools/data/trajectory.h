// The one trajectory type every loader produces (OpenACC platoon files, ARED ring files, CIRCLES
// I-24 drives).
//
// Per vehicle: contiguous segments on a uniform time grid, each holding time [s], speed [m/s],
// bumper-to-bumper gap to its leader [m], the leader's id, and acceleration [m/s^2] from the
// smoothing differentiator in differentiator.h (never raw differences of the samples).
//
// Missing samples: a hole of at most kMaxInterpolatedHole_s is bridged by linear interpolation
// of speed and gap (counted in interpolated_samples); a longer hole, or a change of leader, ends
// the segment. Segments shorter than kMinSegmentSamples are dropped (too short to differentiate).
// Gaps are kept as measured, including slightly negative values (GNSS noise in OpenACC, down to
// about -2.5 m): clipping them would bias the gap derivative and the spacing error; the
// consistency report counts them.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace l2d::data {

// Plausibility bounds, checked by every loader on every cell (a value outside is a DataError
// naming file, line and column) and by the resampler, so that a corrupt or hostile file can
// neither carry absurd values (1e308 m/s) into a calibration nor make a loader allocate without
// bound. The shipped data stay far inside them (speeds 0-37.4 m/s, gaps -2.5-252 m, 10 Hz).
/// Speeds [m/s]: [0, kMaxPlausibleSpeedMps] (360 km/h); relative speeds within +-kMaxPlausibleSpeedMps.
inline constexpr double kMaxPlausibleSpeedMps = 100.0;
/// Gaps [m]: [kMinPlausibleGapM, kMaxPlausibleGapM] (negative values are GNSS noise, kept as measured).
inline constexpr double kMinPlausibleGapM = -10.0;
inline constexpr double kMaxPlausibleGapM = 1000.0;
/// Times [s]: |t| <= kMaxPlausibleTimeS (Unix times fit).
inline constexpr double kMaxPlausibleTimeS = 1e10;
/// Sample step [s] of a file, and of a resampling: [kMinSampleStepS, kMaxSampleStepS].
inline constexpr double kMinSampleStepS = 1e-3;
inline constexpr double kMaxSampleStepS = 10.0;
/// Grid points a loader may allocate for a file of R data rows: 10 R + kMaxExtraGridPoints
/// (holes); more means the times are spread implausibly (one row a year later).
inline constexpr std::size_t kMaxExtraGridPoints = 1'000'000;
/// Samples one resampling may produce over a whole data set (e.g. calibrate --dt 1e-9).
inline constexpr std::size_t kMaxResampledSamples = 20'000'000;

/// Throws DataError("<file>: ...") unless dt_s is in [kMinSampleStepS, kMaxSampleStepS] and
/// span_s / dt_s + 1 grid points fit the limit above for `rows` data rows; returns that count.
std::size_t checked_grid_points(double span_s, double dt_s, std::size_t rows, const std::string& file);

/// Longest run of missing samples [s] bridged by linear interpolation (3 samples at 10 Hz).
inline constexpr double kMaxInterpolatedHole_s = 0.3;
/// Shortest segment kept [samples].
inline constexpr std::size_t kMinSegmentSamples = 3;

struct TrajectorySegment {
    std::string leader_id;  ///< "" when no leader is measured (gap_m is then all NaN)
    double dt_s = 0.0;      ///< uniform sample spacing [s]
    std::vector<double> time_s;
    std::vector<double> speed_mps;
    std::vector<double> gap_m;       ///< to leader_id, bumper to bumper
    std::vector<double> accel_mps2;  ///< smoothed derivative of speed_mps
    std::size_t interpolated_samples = 0;  ///< source samples bridged by interpolation

    std::size_t size() const { return time_s.size(); }
    double t_begin_s() const { return time_s.front(); }
    double t_end_s() const { return time_s.back(); }
};

struct VehicleTrajectory {
    std::string vehicle_id;
    std::vector<TrajectorySegment> segments;  ///< in time order, non-overlapping
    std::size_t sample_count() const;
};

struct Dataset {
    std::string source_path;
    std::string format;  ///< "openacc", "ared" or "circles"
    double dt_s = 0.0;   ///< nominal sample spacing of the file [s]
    std::size_t data_rows = 0;  ///< data rows read (after metadata and header)
    std::vector<VehicleTrajectory> vehicles;  ///< in file order (OpenACC: by vehicle number)

    /// nullptr when absent.
    const VehicleTrajectory* find(const std::string& vehicle_id) const;
    /// Throws DataError("<file>: no vehicle '<id>' (vehicles: ...)").
    const VehicleTrajectory& at(const std::string& vehicle_id) const;
};

/// One vehicle's raw samples on the grid t0_s + i * dt_s; NaN marks a missing value.
/// leader_id[i] == "" means sample i has no leader (its gap is then ignored).
struct GriddedSamples {
    std::string vehicle_id;
    double t0_s = 0.0;
    double dt_s = 0.0;
    std::vector<double> speed_mps;
    std::vector<double> gap_m;
    std::vector<std::string> leader_id;
};

/// `points` grid points from t0_s every dt_s [s] of vehicle `id`: every speed and gap NaN (missing),
/// no leader; a loader fills in the points its rows give.
GriddedSamples empty_samples(std::string id, double t0_s, double dt_s, std::size_t points);

/// Splits into segments, interpolates short holes and computes acceleration (rules above).
VehicleTrajectory build_trajectory(const GriddedSamples& samples);

}  // namespace l2d::data
