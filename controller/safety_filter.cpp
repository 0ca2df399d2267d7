#include "controller/safety_filter.h"

#include "controller/checks.h"

#include <algorithm>
#include <cmath>

namespace l2d {

namespace {

// Lowering by less than this is rounding, not an intervention worth counting.
constexpr double kInterventionTolMps2 = 1e-9;

}  // namespace

void validate(const SafetyFilterParams& params) {
    require_positive(params.av_decel_mps2, "av_decel_mps2");
    require_positive(params.leader_decel_mps2, "leader_decel_mps2");
    require_non_negative(params.margin_m, "margin_m");
    require_positive(params.max_decel_mps2, "max_decel_mps2");
}

SafetyFilter::SafetyFilter(const SafetyFilterParams& params) : params_(params) {
    validate(params_);
}

double SafetyFilter::filter_mps2(const Observation& obs, double a_cmd_mps2, double dt_s) {
    require_positive(dt_s, "dt_s");
    const double v = obs.speed_mps;
    const double v_l = obs.leader_speed_mps;
    const double budget_m = obs.gap_m - params_.margin_m + v_l * dt_s +
                            v_l * v_l / (2.0 * params_.leader_decel_mps2);
    double a_safe = std::max(-params_.max_decel_mps2, -v / dt_s);
    if (budget_m >= 0.0) {
        const double v_next_max =
            2.0 * budget_m /
            (dt_s + std::sqrt(dt_s * dt_s + 2.0 * budget_m / params_.av_decel_mps2));
        a_safe = std::max(a_safe, (v_next_max - v) / dt_s);
    }
    const double a_out = std::min(a_cmd_mps2, a_safe);
    last_intervened_ = a_out < a_cmd_mps2 - kInterventionTolMps2;
    if (last_intervened_) ++interventions_;
    return a_out;
}

void SafetyFilter::reset() {
    interventions_ = 0;
    last_intervened_ = false;
}

}  // namespace l2d
