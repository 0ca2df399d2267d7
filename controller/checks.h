// Loud precondition checks shared by the controllers' validate() functions and tick methods.
// Each throws ControllerError naming the offending field and its value (as format_number writes it,
// the shortest text that reads back as it: at 6 digits 10.000001 s read "(got 10)" beside a bound
// of 10, a break-it review), so a bad config or a bad engine step length fails at the first call
// instead of producing NaN accelerations.
#pragma once

#include "car_following.h"
#include "registry.h"
#include "../common/format.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string_view>

namespace l2d {

namespace detail {
[[noreturn]] inline void throw_bad_value(std::string_view what, std::string_view rule,
                                         double value) {
    std::ostringstream msg;
    msg << what << " must be finite and " << rule << " (got " << format_number(value) << ')';
    throw ControllerError(msg.str());
}
}  // namespace detail

inline void require_positive(double value, std::string_view what) {
    if (!std::isfinite(value) || value <= 0.0) detail::throw_bad_value(what, "> 0", value);
}

inline void require_non_negative(double value, std::string_view what) {
    if (!std::isfinite(value) || value < 0.0) detail::throw_bad_value(what, ">= 0", value);
}

inline void require_negative(double value, std::string_view what) {
    if (!std::isfinite(value) || value >= 0.0) detail::throw_bad_value(what, "< 0", value);
}
inline void require_finite(double value, std::string_view what) {
    if (!std::isfinite(value)) {
        std::ostringstream msg;
        msg << what << " must be finite (got " << format_number(value) << ')';
        throw ControllerError(msg.str());
    }
}
/// Largest speed magnitude [m/s] an observation may hold: no road vehicle comes near it, and far
/// beyond it the laws' powers overflow (the IDM's (v/v0)^delta was -inf at 1e308 m/s).
constexpr double kMaxObservedSpeed_mps = 1000.0;
/// An observation a controller or the safety filter can act on: every field finite (a gap below 0
/// is an overlap; a speed measured with sensor noise may be a little below 0), speeds within
/// +-kMaxObservedSpeed_mps. The bridge's observations always are; the Python module's callers pass
/// anything, and one NaN would stay in a stateful controller's memory (PI with saturation's mean
/// speed) for good.
inline void require_valid_observation(const Observation& obs) {
    require_finite(obs.gap_m, "gap_m");
    require_finite(obs.speed_mps, "speed_mps");
    require_finite(obs.leader_speed_mps, "leader_speed_mps");
    for (const auto& [value, what] : {std::pair{obs.speed_mps, "speed_mps"}, std::pair{obs.leader_speed_mps, "leader_speed_mps"}})
        if (std::abs(value) > kMaxObservedSpeed_mps) {
            std::ostringstream msg;
            msg << what << " must be within +-" << kMaxObservedSpeed_mps << " m/s (got " << format_number(value) << ')';
            throw ControllerError(msg.str());
        }
}
/// The controller tick lengths [s] the project runs at (`run --step-length`, a .sumocfg's
/// step-length, the Python module's dt_s): SUMO aborts on an assertion at 20 s, and below 1 ms a
/// controller's windows become millions of samples (FollowerStopper's 10 s mean at 1e-9 s asked
/// for 10^10).
inline constexpr double kMinStepLength_s = 0.001;
inline constexpr double kMaxStepLength_s = 10.0;
inline void require_step_length(double dt_s, std::string_view what) {
    if (!(dt_s >= kMinStepLength_s && dt_s <= kMaxStepLength_s)) {
        std::ostringstream msg;
        msg << what << " must be in [" << kMinStepLength_s << ", " << kMaxStepLength_s << "] s (got " << format_number(dt_s) << ')';
        throw ControllerError(msg.str());
    }
}

/// The SVO angle [rad] of the learned controllers: in [0, pi/2].
inline void require_svo_angle(double phi_rad, std::string_view what) {
    if (!(phi_rad >= 0.0 && phi_rad <= 1.5707963267948966 + 1e-12)) {
        std::ostringstream msg;
        msg << what << " must be in [0, pi/2] (got " << format_number(phi_rad) << ')';
        throw ControllerError(msg.str());
    }
}

/// How far outside [0, pi/2] a given SVO angle may be and still be taken as the bound [rad]:
/// 1.5708 (pi/2 to 4 decimals) is 3.7e-6 above pi/2.
inline constexpr double kSvoAngleTolerance_rad = 1e-4;

/// A user's SVO angle [rad] as the controllers take it: within kSvoAngleTolerance_rad of [0, pi/2]
/// it is clamped onto it, else ControllerError. `run --phi` and the Python module's phi_rad both
/// (a break-it review: 1.5708 ran as pi/2 in the CLI and was refused in Python).
inline double svo_angle_within_tolerance(double phi_rad, std::string_view what) {
    if (!(phi_rad >= -kSvoAngleTolerance_rad && phi_rad <= 1.5707963267948966 + kSvoAngleTolerance_rad)) {
        std::ostringstream msg;
        msg << what << " must be in [0, pi/2] (tolerance " << kSvoAngleTolerance_rad << " rad; got " << format_number(phi_rad) << ')';
        throw ControllerError(msg.str());
    }
    return std::clamp(phi_rad, 0.0, 1.5707963267948966);
}

}  // namespace l2d
