// Smoothing differentiator for 10-30 Hz measured signals (acceleration from speed, gap rate
// from gap): a Savitzky-Golay derivative. At each sample, a quadratic in time is fitted by least
// squares to the 2h+1 samples around it, h = max(1, round(half_window_s / dt_s)), and the slope
// of the fitted quadratic at that sample is returned. Near the ends the window is shifted inward
// (kept at 2h+1 samples) rather than truncated; a series shorter than the window uses all of it.
// Default window: +-0.5 s (11 samples at 10 Hz, 31 at 30 Hz), which removes the sample-to-sample
// noise of raw differences while keeping braking transients of about 1 s.
#pragma once

#include <vector>

namespace l2d::data {

inline constexpr double kDerivativeHalfWindow_s = 0.5;

/// dy/dt [unit of y per s] for y sampled every dt_s (> 0). Size 1 -> {0}; size 2 -> both
/// samples get the difference quotient; size >= 3 -> the quadratic fit above.
std::vector<double> smoothed_derivative(const std::vector<double>& y, double dt_s,
                                        double half_window_s = kDerivativeHalfWindow_s);

}  // namespace l2d::data
