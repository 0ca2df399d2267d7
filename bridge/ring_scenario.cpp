// Scenario "ring": one closed lane of length L (default 260 m, 22 vehicles: the Tucson field
// test; --ring-length 230 gives Sugiyama's ring). No lead vehicle: every vehicle follows the one
// ahead, v1 follows vN. AVs at the chosen positions (default v1), IDM humans elsewhere.
//
// Initial state (t = 0): equal spacing L/N, everybody at the uniform-flow IDM equilibrium speed
// of the default human parameters for that gap (an unstable equilibrium for the wave-forming set;
// --perturbation P moves each initial position by a seeded uniform draw in [-P, P] m, which is
// what makes the human-only ring form stop-and-go waves).
#include "common/error.h"
#include "bridge/scenario.h"
#include "common/format.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace l2d {
namespace {

constexpr int kDefaultVehicles = 22;
constexpr double kDefaultLength_m = 260.0;
constexpr double kDefaultDuration_s = 300.0;

ScenarioSpec make_ring(const ScenarioOptions& opt) {
    if (opt.lanes != 0 || opt.demand_vph != 0 || opt.initial_gap_m != 0 || !opt.replay_positions.empty())
        throw InputError("--scenario ring: --lanes, --demand, --initial-gap and --replay do not apply (the ring's "
                         "vehicles are spaced evenly; a ring of several lanes is ring2)");
    const int n = opt.vehicles == 0 ? kDefaultVehicles : opt.vehicles;
    const double length_m = opt.ring_length_m > 0.0 ? opt.ring_length_m : kDefaultLength_m;
    if (n < 2) throw InputError("--vehicles: a ring needs at least 2 vehicles, got " + std::to_string(n));
    const double gap_m = length_m / n - kVehicleLength_m;
    if (gap_m < 1.0)
        throw InputError("--ring-length: " + format_number(length_m) + " m is too short for " + std::to_string(n) +
                         " vehicles of 5 m (gap " + format_significant(gap_m, 4) + " m)");
    std::vector<int> avs = opt.av_positions_given ? opt.av_positions : std::vector<int>{1};
    for (int p : avs)
        if (p < 1 || p > n)
            throw InputError("--av: position " + std::to_string(p) + " is out of range 1.." + std::to_string(n));
    ScenarioSpec spec;
    spec.name = "ring";
    spec.closed = true;
    spec.road_length_m = length_m;
    spec.duration_s = opt.duration_s > 0.0 ? opt.duration_s : kDefaultDuration_s;
    const double v_eq = idm_equilibrium_speed_mps(opt.default_idm, gap_m);
    spec.vehicles.resize(static_cast<std::size_t>(n));
    std::size_t humans = 0;  // humans placed so far, from the front: the next one's driver (--idm-params d rows)
    for (int k = 0; k < n; ++k) {
        VehicleSpec& veh = spec.vehicles[static_cast<std::size_t>(k)];
        veh.id = "v" + std::to_string(k + 1);
        veh.role = std::find(avs.begin(), avs.end(), k + 1) != avs.end() ? Role::Av : Role::Human;
        veh.idm = scenario_vehicle_idm(opt, veh.id,
                                       veh.role == Role::Human ? std::optional<std::size_t>(humans++) : std::nullopt);
        veh.length_m = kVehicleLength_m;
        veh.speed_mps = v_eq;
        // v1 furthest along; the phase keeps every vehicle clear of the two edge boundaries that
        // SUMO's ring network has at 0 and L/2 (a vehicle inserted across a boundary is not seen).
        veh.position_m = (n - 1 - k) * (length_m / n);
    }
    if (opt.perturbation_m > 0.0) {
        if (opt.perturbation_m > 0.25 * gap_m)
            throw InputError("--perturbation: " + format_number(opt.perturbation_m) + " m is more than a quarter of the gap (" +
                             format_significant(gap_m, 4) + " m)");
        std::mt19937_64 rng(opt.seed);
        std::uniform_real_distribution<double> offset(-opt.perturbation_m, opt.perturbation_m);
        // Positions stay in odometer form (v1 furthest along, possibly just outside [0, L)):
        // the order is kept because the offsets are below a quarter of the gap.
        for (auto& veh : spec.vehicles) veh.position_m += offset(rng);
    }
    const double spacing = length_m / n;
    double best_phase = 0.0, best_clear = -1.0;
    for (int step = 0; step < 100; ++step) {
        const double phase = spacing * step / 100.0;
        double clear = 1e9;
        for (const auto& veh : spec.vehicles) {
            const double half = length_m / 2.0;
            const double local = std::fmod(std::fmod(veh.position_m + phase, half) + half, half);
            clear = std::min(clear, local - kVehicleLength_m);
        }
        if (clear > best_clear) {
            best_clear = clear;
            best_phase = phase;
        }
    }
    for (auto& veh : spec.vehicles) veh.position_m += best_phase;
    return spec;
}

const ScenarioRegistrar registrar("ring", "closed single lane (default 22 vehicles on 260 m)", false, make_ring);

}  // namespace
}  // namespace l2d
