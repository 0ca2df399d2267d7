// Scenario "platoon": one straight lane; v1 replays the lead profile, AVs at the chosen
// positions, IDM humans elsewhere.
//
// Initial state (t = 0): every vehicle drives at the lead profile's first speed v(0); each
// follower starts at its own IDM equilibrium gap for that speed, s_e = (s0 + v tau) /
// sqrt(1 - (v/v0)^delta) (AVs use the default human parameters), unless --initial-gap sets one
// gap for all (then every vehicle starts at v(0)). A follower whose v0 is at or below the speed
// of the vehicle in front of it (e.g. a city-calibrated human behind a freeway lead, where no
// equilibrium gap exists) starts instead at kStartFractionOfV0 * v0, at its equilibrium gap for
// that speed, and the vehicles behind it start no faster than it; with every v0 above v(0) all
// start at v(0) as before. The rear vehicle's back bumper starts 10 m after the lane start; the
// lane is long enough for the lead's whole trip plus 500 m.
#include "common/error.h"
#include "bridge/lead_profile.h"
#include "bridge/scenario.h"
#include "common/format.h"

#include <algorithm>
#include <cmath>

namespace l2d {
namespace {

constexpr int kDefaultVehicles = 5;
constexpr int kDefaultAvPosition = 2;
constexpr double kRearClearance_m = 10.0;
constexpr double kRoadMargin_m = 500.0;
/// Start speed, as a share of v0, of a follower that cannot keep up with the vehicle in front:
/// close enough to v0 to be a free-flow state, far enough below it that the equilibrium gap is
/// finite and moderate (0.9 v0 with the default IDM: 49.5 m at 27 m/s).
constexpr double kStartFractionOfV0 = 0.9;

ScenarioSpec make_platoon(const ScenarioOptions& opt) {
    if (opt.lead_profile == nullptr) throw InputError("--lead-profile: the platoon scenario needs a lead profile");
    // Options of other scenarios would be ignored without a word (a README review: --perturbation
    // ran with exit 0 and a byte-identical result).
    if (opt.ring_length_m != 0 || opt.perturbation_m != 0 || opt.lanes != 0 || opt.demand_vph != 0)
        throw InputError("--scenario platoon: --ring-length, --perturbation, --lanes and --demand do not apply "
                         "(the platoon's gaps: --initial-gap)");
    const int n = opt.vehicles == 0 ? kDefaultVehicles : opt.vehicles;
    if (n < 2) throw InputError("--vehicles: a platoon needs at least 2 vehicles, got " + std::to_string(n));
    // The default AV position gives way to a replayed vehicle there.
    std::vector<int> avs = opt.av_positions_given ? opt.av_positions : std::vector<int>{kDefaultAvPosition};
    if (!opt.av_positions_given &&
        std::find(opt.replay_positions.begin(), opt.replay_positions.end(), kDefaultAvPosition) != opt.replay_positions.end())
        avs.clear();
    for (int p : avs)
        if (p < 2 || p > n)
            throw InputError("--av: position " + std::to_string(p) + " is out of range 2.." + std::to_string(n) +
                             " (v1 is the lead, which replays the lead profile)");
    for (int p : opt.replay_positions) {
        if (p < 2 || p > n)
            throw InputError("--replay: position " + std::to_string(p) + " is out of range 2.." + std::to_string(n));
        if (std::find(avs.begin(), avs.end(), p) != avs.end())
            throw InputError("--replay: position " + std::to_string(p) + " is also an AV (--av)");
    }
    const LeadProfile& lead = *opt.lead_profile;
    ScenarioSpec spec;
    spec.name = "platoon";
    spec.closed = false;
    spec.duration_s = opt.duration_s > 0.0 ? opt.duration_s : lead.duration_s();
    if (spec.duration_s > lead.duration_s() + 1e-9)
        throw InputError("--duration: " + format_number(spec.duration_s) + " s is longer than the lead profile (" +
                         format_number(lead.duration_s()) + " s in " + lead.source() + ")");
    const double v_init = lead.speed_mps(0.0);
    spec.vehicles.resize(static_cast<std::size_t>(n));
    std::size_t humans = 0;  // humans placed so far, from the front: the next one's driver (--idm-params d rows)
    for (int k = 0; k < n; ++k) {
        VehicleSpec& veh = spec.vehicles[static_cast<std::size_t>(k)];
        veh.id = "v" + std::to_string(k + 1);
        const auto listed = [k](const std::vector<int>& positions) {
            return std::find(positions.begin(), positions.end(), k + 1) != positions.end();
        };
        veh.role = k == 0 ? Role::Lead : listed(avs) ? Role::Av : listed(opt.replay_positions) ? Role::Replay : Role::Human;
        veh.idm = scenario_vehicle_idm(opt, veh.id,
                                       veh.role == Role::Human ? std::optional<std::size_t>(humans++) : std::nullopt);
        veh.speed_mps = v_init;
        veh.length_m = kVehicleLength_m;
        if (veh.role == Role::Lead) veh.profile = opt.lead_profile;
        if (veh.role == Role::Replay) {
            const auto at = std::find(opt.replay_positions.begin(), opt.replay_positions.end(), k + 1);
            const std::size_t r = static_cast<std::size_t>(at - opt.replay_positions.begin());
            if (r >= opt.replay_profiles.size() || !opt.replay_profiles[r])
                throw InputError("--replay: no profile for " + veh.id);
            veh.profile = opt.replay_profiles[r];
        }
    }
    // Start speeds, front to back (equilibrium placement only; rule in the header).
    if (opt.initial_gap_m <= 0.0)
        for (int k = 1; k < n; ++k) {
            VehicleSpec& veh = spec.vehicles[static_cast<std::size_t>(k)];
            const IdmParams& gap_model = veh.role == Role::Human ? veh.idm : opt.default_idm;
            const double ahead_mps = spec.vehicles[static_cast<std::size_t>(k - 1)].speed_mps;
            veh.speed_mps = ahead_mps < gap_model.v0_mps ? ahead_mps : kStartFractionOfV0 * gap_model.v0_mps;
        }
    // Place from the back: the rear vehicle's front bumper first, then each leader ahead of it.
    double front_m = kRearClearance_m + kVehicleLength_m;
    for (int k = n - 1; k >= 0; --k) {
        VehicleSpec& veh = spec.vehicles[static_cast<std::size_t>(k)];
        veh.position_m = front_m;
        if (k == 0) break;
        const IdmParams& gap_model = veh.role == Role::Human ? veh.idm : opt.default_idm;
        double gap = opt.initial_gap_m;
        if (gap <= 0.0) gap = idm_equilibrium_gap_m(gap_model, veh.speed_mps);
        front_m += gap + spec.vehicles[static_cast<std::size_t>(k - 1)].length_m;
    }
    spec.road_length_m = spec.vehicles.front().position_m + lead.distance_m() + kRoadMargin_m;
    return spec;
}

const ScenarioRegistrar registrar("platoon", "straight single lane, v1 replays the lead profile", true,
                                  make_platoon);

}  // namespace
}  // namespace l2d
