// The ring-road stop-and-go benchmark (Sugiyama's 22 vehicles on 230 m, the Tucson field test's
// 22 on 260 m). Humans: the wave-forming IDM set (speedDev 0) with seeded initial-position
// perturbations. One AV (v1) drives as an IDM human until av_start_s, then as the controller
// under test; metrics are taken over [window_start_s, duration_s]. Every controller sees the same
// seeds, hence the same perturbations.
#pragma once

#include "bridge/scenario.h"
#include "controller/registry.h"
#include "tools/ring/ring_metrics.h"

#include <string>
#include <vector>

namespace l2d {

struct RingBenchmarkConfig {
    std::vector<double> ring_lengths_m{230.0, 260.0};
    int vehicles = 22;
    std::vector<unsigned long long> seeds{1, 2, 3};
    std::vector<std::string> engines{"sumo", "euler"};
    double duration_s = 900.0;
    double av_start_s = 300.0;        ///< waves form with the AV driving as a human first
    double window_start_s = 600.0;    ///< metrics from here to the end
    double perturbation_m = 0.5;      ///< initial positions moved by uniform(-p, p)
    double follower_stopper_ratio = 0.9;  ///< FollowerStopper r = ratio x uniform-flow speed
    std::string model_path;           ///< for the lstm rows ("" = shipped model)
    std::string work_dir;             ///< scratch for SUMO files
};

/// One row of the benchmark: which controller drives the AV, and how.
struct RingCase {
    std::string label;       ///< "human (IDM)", "FollowerStopper", "lstm phi=pi/4", ...
    std::string controller;  ///< registry name
    ControllerConfig config;
    bool safety_filter = true;
};

/// The controllers compared: the IDM baseline (a human: no safety filter), FollowerStopper with
/// r = ratio x uniform-flow speed, PI with saturation, and the LSTM at phi 0, pi/4, pi/2 when the
/// `lstm` controller is registered.
std::vector<RingCase> ring_cases(const RingBenchmarkConfig& config, double uniform_flow_speed_mps);

/// Uniform-flow speed [m/s] of the default human IDM on a ring: every vehicle at the same gap. Not
/// a bound: an AV keeping a shorter gap leaves the humans longer ones (2 vehicles on 260 m: PI 29.87
/// m/s against 29.51).
double ring_uniform_flow_speed_mps(double ring_length_m, int vehicles);

struct RingRunResult {
    double ring_length_m = 0;
    std::string engine, label;
    unsigned long long seed = 0;
    RingMetrics metrics;
    long long collisions = 0, interventions = 0;
    double dt_s = 0;
};

/// The ring scenario of one run (the registry's "ring": `vehicles` on `ring_length_m`, the AV v1,
/// the seed's perturbation). Throws InputError for a layout the ring refuses (too short a ring, a
/// perturbation above a quarter of the gap), naming the benchmark's options (--rings, not run's
/// --ring-length), so that a command can check every run before the first.
ScenarioSpec ring_scenario(const RingBenchmarkConfig& config, double ring_length_m, unsigned long long seed);

/// Runs one case in-process (SUMO may be loaded again after each run). `timespace_csv` ("" = none)
/// receives a time-space sample every 0.5 s.
RingRunResult run_ring_case(const RingBenchmarkConfig& config, double ring_length_m, const std::string& engine,
                            const RingCase& c, unsigned long long seed, const std::string& timespace_csv);

}  // namespace l2d
