// Loud precondition checks shared by the controllers' validate() functions and tick methods.
// Each throws ControllerError naming the offending field and its value, so a bad config or a
// bad engine step length fails at the first call instead of producing NaN accelerations.
#pragma once

#include "controller/registry.h"

#include <cmath>
#include <sstream>
#include <string_view>

namespace l2d {

namespace detail {
[[noreturn]] inline void throw_bad_value(std::string_view what, std::string_view rule,
                                         double value) {
    std::ostringstream msg;
    msg << what << " must be finite and " << rule << " (got " << value << ')';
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

}  // namespace l2d
