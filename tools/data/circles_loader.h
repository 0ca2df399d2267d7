// Loader for the CIRCLES I-24 layout (one instrumented human-driven car on Interstate 24 and the
// vehicle its radar sees ahead; data/circles-i24-train/, see its PROVENANCE.md):
//   header  Time,Velocity,Acceleration,SpaceGap,RelativeVelocity,...  (any order; the columns
//           Time, Velocity, SpaceGap and RelativeVelocity are required, others are ignored)
//   rows    one per sample, 10 Hz; an empty cell (or `nan`) is a missing value
// Units (measured on the 28 shipped drives by tests/data/circles_loader_test.cpp):
//   Time              Unix time [s], 0.1 s steps
//   Velocity          ego speed in km/h (divided by 3.6 here): the time integral of Velocity/3.6
//                     is 98.7-99.3 % of the GPS path length of every drive, median speeds
//                     7.9-32.3 m/s
//   SpaceGap          radar gap to the vehicle in front [m]
//   RelativeVelocity  leader speed minus ego speed [m/s]
//   Acceleration      ignored (inconsistent with d Velocity/dt); acceleration is differentiated
// Output: vehicle "ego" (the test vehicle, speed Velocity/3.6) and one vehicle "radar<k>" per
// radar target stint k = 1, 2, ... (speed = ego speed + RelativeVelocity, no gap of its own).
// The ego's gap is SpaceGap to the current radar<k>; a sample without a usable gap has no leader
// (its speed is kept), so the ego's speed stays continuous across leader changes.
// Radar target switches: the radar switches target at cut-ins and lane changes, and the files
// smear such a switch over a few samples (ramps of 5-30 m per 0.1 s). A sample is "no target"
// when SpaceGap is missing, above kMaxRadarGap_m (session 2021-03-31 writes 252 for no target),
// or differs from the previous sample's gap by more than kTargetSwitchJump_m (25 m/s relative
// speed; 99.5 % of all sample-to-sample gap changes in the 28 drives are below 2.0 m, measured
// with a one-off script when this loader was written); the next sample with a
// usable gap starts a new leader radar<k+1>. A leader change therefore always ends the ego's
// following segment (trajectory.h), and no gap is ever interpolated across a switch.
// Missing RelativeVelocity: the leader's speed is missing there (a hole in radar<k>; short holes
// are bridged by trajectory.h, longer ones cut the following records). It is not derived from
// d SpaceGap/dt: on the 26 drives with RelativeVelocity, ego speed + d SpaceGap/dt
// (+-0.5 s slope, between target switches) differs from ego speed + RelativeVelocity by
// 1.76 m/s RMS, as much as RelativeVelocity's own RMS (1.71 m/s), so the derived value would be
// mostly noise (the test finds a correlation of only 0.53 on a dense-traffic drive). Session
// 2021-03-31 (both drives) has no RelativeVelocity at all: it yields ego speeds (lead profiles)
// but no car-following records.
// Grid: the step is the median Time step; every row must lie within a quarter step of the grid
// t0 + i * step, missing grid points are holes of every column.
// Throws DataError("<file>:<line>: <problem>") for a missing file or column, a row with the wrong
// number of cells, a non-numeric cell, a missing Time, a Time that does not increase or is off the
// grid, a negative Velocity or SpaceGap, or fewer than 2 rows.
#pragma once

#include "tools/data/trajectory.h"

#include <string>

namespace l2d::data {

/// A gap change above this in one sample [m] is a radar target switch.
inline constexpr double kTargetSwitchJump_m = 2.5;
/// A gap above this [m] means "no target" (beyond the radar's range of ~140 m seen in the data).
inline constexpr double kMaxRadarGap_m = 200.0;
/// Vehicle id of the instrumented car.
inline constexpr const char* kCirclesEgoId = "ego";

Dataset load_circles(const std::string& path);

}  // namespace l2d::data
