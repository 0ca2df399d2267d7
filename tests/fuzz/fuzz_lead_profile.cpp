// Fuzz target: the lead profile reader (bridge/lead_profile.h, what `run --lead-profile` and
// `--replay` read). Any input must either load or throw the project's InputError; a loaded profile
// must answer speed and distance queries with finite numbers inside its own bounds.
#include "bridge/lead_profile.h"
#include "tests/fuzz/fuzz_input.h"

#include <cmath>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const l2d::LeadProfile p = l2d::LeadProfile::load(l2d::fuzz::input_file(data, size, ".csv"));
        const double d = p.duration_s();
        for (double t : {-1.0, 0.0, 0.5 * d, d, d + 1.0}) {
            const double v = p.speed_mps(t);
            if (!(v >= 0.0 && v <= l2d::kMaxLeadSpeedMps)) std::abort();
        }
        if (!std::isfinite(p.distance_m()) || !(p.max_speed_mps() <= l2d::kMaxLeadSpeedMps)) std::abort();
    } catch (const l2d::InputError&) {
    }
    return 0;
}
