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
    require_step_length(dt_s, "dt_s");
    require_valid_observation(obs);
    // A command that is not a finite number (a faulty controller) would pass min() untouched (NaN)
    // or stop the vehicle in one tick (-inf): it is taken as 0 (hold speed), lowered as far as the
    // rule needs, and counted as an intervention.
    const bool not_a_number = !std::isfinite(a_cmd_mps2);
    const double a_in = not_a_number ? 0.0 : a_cmd_mps2;
    const double a_out = safety_filter_law_mps2(params_, obs.gap_m, obs.speed_mps, obs.leader_speed_mps, a_in, dt_s);
    last_intervened_ = not_a_number || a_out < a_in - kInterventionTolMps2;
    if (last_intervened_) ++interventions_;
    return a_out;
}

void SafetyFilter::reset() {
    interventions_ = 0;
    last_intervened_ = false;
}

}  // namespace l2d
