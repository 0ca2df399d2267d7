// Lead-vehicle speed profile: a CSV with header `t_s,speed_mps` (time [s], strictly increasing,
// speed [m/s], finite and >= 0), linearly interpolated to whatever dt the engine runs at.
// Plausibility bounds, checked on loading: speed in [0, kMaxLeadSpeedMps], time in
// [-kMaxLeadProfileTimeS, kMaxLeadProfileTimeS], profile length (last minus first time) at most
// kMaxLeadProfileDurationS, 2 to kMaxLeadProfileSamples samples; the file must be a regular file
// of at most kMaxSmallCsvBytes (common/input_file.h).
#pragma once

#include "../common/error.h"

#include <string>
#include <vector>

namespace l2d {

inline constexpr double kMaxLeadSpeedMps = 100.0;           ///< 360 km/h
inline constexpr double kMaxLeadProfileDurationS = 86400.0;  ///< one day
inline constexpr double kMaxLeadProfileTimeS = 1e10;         ///< |t_s| (Unix times fit)
inline constexpr std::size_t kMaxLeadProfileSamples = 2'000'000;

class LeadProfile {
public:
    /// Loads and validates `path`; throws InputError("<path>:<line>: <problem>").
    static LeadProfile load(const std::string& path);
    /// Validates the text of a profile file (as load does); `source` names it in messages.
    static LeadProfile parse(const std::string& text, const std::string& source);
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
