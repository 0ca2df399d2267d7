// Lead-vehicle speed profile: a CSV with header `t_s,speed_mps` (time [s], strictly increasing,
// speed [m/s], finite and >= 0), linearly interpolated to whatever dt the engine runs at.
#pragma once

#include "common/error.h"

#include <string>
#include <vector>

namespace l2d {

class LeadProfile {
public:
    /// Loads and validates `path`; throws InputError("<path>:<line>: <problem>").
    static LeadProfile load(const std::string& path);
    LeadProfile(std::vector<double> t_s, std::vector<double> speed_mps, std::string source);

    /// Speed [m/s] at time t [s] from the first sample (linear interpolation; held constant
    /// before the first and after the last sample).
    double speed_mps(double t_s) const;
    /// Profile length [s] (last time minus first time).
    double duration_s() const { return t_s_.back() - t_s_.front(); }
    /// Distance [m] covered between t = 0 and t = duration_s (trapezoid rule, exact for the
    /// piecewise-linear profile).
    double distance_m() const;
    double max_speed_mps() const;
    const std::string& source() const { return source_; }

private:
    std::vector<double> t_s_;
    std::vector<double> speed_mps_;
    std::string source_;
    mutable std::size_t cursor_ = 0;  // interpolation is called with increasing t: O(1) per call
};

}  // namespace l2d
