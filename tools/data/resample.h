// Resampling of trajectories to another uniform step (e.g. the engines' 0.033 s or 1/30 s).
// Speed and gap are linearly interpolated at t_begin + j * dt_s for j = 0, 1, ... while the time
// stays within the segment (the last partial step is not extrapolated); acceleration is then
// recomputed from the resampled speed with the smoothing differentiator (same time window), so
// it is consistent with the new speed samples. Segment boundaries and leaders are preserved.
#pragma once

#include "tools/data/trajectory.h"

namespace l2d::data {

/// Throws DataError if dt_s is not finite and > 0, is outside [kMinSampleStepS, kMaxSampleStepS]
/// (trajectory.h), or would give more than kMaxResampledSamples samples in all.
TrajectorySegment resample(const TrajectorySegment& segment, double dt_s);
VehicleTrajectory resample(const VehicleTrajectory& vehicle, double dt_s);
Dataset resample(const Dataset& dataset, double dt_s);

/// Value at time t_s of a series sampled at t0_s + i * dt_s (linear; t_s must lie in range).
double interpolate_uniform(const std::vector<double>& y, double t0_s, double dt_s, double t_s);

}  // namespace l2d::data
