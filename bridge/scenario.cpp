#include "bridge/scenario.h"

#include "common/checksum.h"
#include "common/csv.h"
#include "common/format.h"
#include "common/error.h"
#include "controller/registry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <sstream>
#include <tuple>

namespace l2d {

const char* role_name(Role role) {
    switch (role) {
        case Role::Lead: return "lead";
        case Role::Av: return "av";
        case Role::Human: return "human";
        case Role::Replay: return "replay";
    }
    return "?";
}

int ScenarioSpec::leader_index(std::size_t i) const {
    if (i > 0) return static_cast<int>(i) - 1;
    return closed ? static_cast<int>(vehicles.size()) - 1 : -1;
}

double ScenarioSpec::gap_m(std::size_t i, double follower_position_m, double leader_position_m) const {
    const std::size_t leader = static_cast<std::size_t>(leader_index(i));
    const double wrap_m = (closed && i == 0) ? road_length_m : 0.0;
    return leader_position_m + wrap_m - follower_position_m - vehicles[leader].length_m;
}

double av_draw(unsigned long long seed, const std::string& id) {
    // splitmix64 finaliser of (seed, FNV-1a of the id): well mixed for ids that differ in one digit.
    std::uint64_t z = fnv1a64(id) ^ (static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
}

bool drawable_vclass(const std::string& vclass) {
    static const std::set<std::string, std::less<>> kDrawable{
        "", "passenger", "private", "taxi", "bus", "coach", "delivery", "truck", "trailer", "evehicle", "hov", "custom1", "custom2"};
    return kDrawable.count(vclass) > 0;
}

bool AvRule::selects(const std::string& id, const std::string& type, const std::string& vclass) const {
    if (std::find(ids.begin(), ids.end(), id) != ids.end()) return true;
    const bool drawn = penetration > 0.0 && av_draw(seed, id) < penetration;
    if (vtype.empty()) return drawn && drawable_vclass(vclass);
    return type == vtype && (penetration <= 0.0 || drawn);
}

void check_at_most(double value, double limit, const std::string& option, const std::string& unit) {
    // Whole numbers in full ("100000 vehicles", not the shortest round trip "1e+05").
    const auto text = [](double x) {
        return std::abs(x) < 1e15 && x == std::floor(x) ? format_fixed(x, 0) : format_number(x);
    };
    if (value > limit)
        throw InputError(option + ": " + text(value) + " " + unit + " is above the limit of " + text(limit) + " " + unit);
}

void check_scenario_options(const ScenarioOptions& o) {
    const auto at_least_zero = [](double x) { return std::isfinite(x) && x >= 0.0; };
    if (o.vehicles < 0) throw InputError("--vehicles: must be positive");
    if (!at_least_zero(o.ring_length_m)) throw InputError("--ring-length: must be positive");
    if (!at_least_zero(o.duration_s))
        throw InputError("--duration: " + format_number(o.duration_s) + " is not a finite number of seconds >= 0");
    if (!at_least_zero(o.initial_gap_m)) throw InputError("--initial-gap: must be >= 0");
    if (!at_least_zero(o.perturbation_m)) throw InputError("--perturbation: must be >= 0");
    if (!at_least_zero(o.demand_vph)) throw InputError("--demand: must be >= 0");
    if (o.lanes < 0) throw InputError("--lanes: must be >= 0");
    check_at_most(o.duration_s, kMaxDuration_s, "--duration", "s");
    check_at_most(o.ring_length_m, kMaxRingLength_m, "--ring-length", "m");
    check_at_most(o.vehicles, kMaxVehicles, "--vehicles", "vehicles");
    check_at_most(o.initial_gap_m, 1000.0, "--initial-gap", "m");
    check_at_most(o.demand_vph, 20000.0, "--demand", "veh/h");
    std::set<int> positions;
    for (const int p : o.av_positions)
        if (!positions.insert(p).second) throw InputError("--av: position " + std::to_string(p) + " listed twice");
}

ScenarioRegistry& ScenarioRegistry::instance() {
    static ScenarioRegistry registry;
    return registry;
}

void load_idm_params_file(const std::string& path, ScenarioOptions& options) {
    const std::vector<std::string> header{"vehicle", "v0_mps", "a_max_mps2", "b_mps2", "s0_m", "tau_s", "delta"};
    const TextTable table = read_text_csv(path, header);
    if (table.rows.empty()) throw InputError(path + ": no parameter rows");
    std::set<std::string> seen;
    std::vector<std::tuple<std::size_t, IdmParams, std::string>> drivers;  // number, parameters, "FILE:LINE"
    for (std::size_t r = 0; r < table.rows.size(); ++r) {
        const auto& row = table.rows[r];
        const std::string line = path + ":" + std::to_string(table.line_numbers[r]);
        const std::string where = line + ": ";
        const std::string& vehicle = row[0];
        if (vehicle != "*" && (vehicle.size() < 2 || (vehicle[0] != 'v' && vehicle[0] != 'd') ||
                               vehicle.find_first_not_of("0123456789", 1) != std::string::npos))
            throw InputError(where + "vehicle must be an id like v3, a driver like d1 or '*', found '" + vehicle + "'");
        if (!seen.insert(vehicle).second) throw InputError(where + "vehicle '" + vehicle + "' listed twice");
        IdmParams p;
        p.v0_mps = parse_number(row[1], where, header[1]);
        p.a_max_mps2 = parse_number(row[2], where, header[2]);
        p.b_mps2 = parse_number(row[3], where, header[3]);
        p.s0_m = parse_number(row[4], where, header[4]);
        p.tau_s = parse_number(row[5], where, header[5]);
        p.delta = parse_number(row[6], where, header[6]);
        try {
            validate_plausible(p);
        } catch (const ControllerError& e) {
            throw InputError(where + e.what());
        }
        if (vehicle == "*") {
            options.default_idm = p;
            options.default_idm_source = line;
        } else if (vehicle[0] == 'd') {
            if (vehicle[1] == '0')
                throw InputError(where + "driver rows are numbered d1, d2, ... without leading zeros, found '" + vehicle + "'");
            if (vehicle.size() > 7) throw InputError(where + "driver number too large in '" + vehicle + "'");
            drivers.emplace_back(std::stoul(vehicle.substr(1)), p, line);
        } else {
            options.idm_by_vehicle[vehicle] = p;
        }
    }
    // Drivers d1..dN in file order or not, but numbered 1..N without a gap.
    std::sort(drivers.begin(), drivers.end(), [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); });
    options.driver_idm.clear();
    options.driver_idm_source.clear();
    for (std::size_t k = 0; k < drivers.size(); ++k) {
        const auto& [number, p, line] = drivers[k];
        if (number != k + 1)
            throw InputError(line + ": driver rows must be numbered d1, d2, ... without a gap; d" +
                             std::to_string(k + 1) + " is missing");
        options.driver_idm.push_back(p);
    }
    if (!drivers.empty()) options.driver_idm_source = std::get<2>(drivers.front());
}

VehicleIdmChoice scenario_vehicle_idm_choice(const ScenarioOptions& options, const std::string& id,
                                             std::optional<std::size_t> human_index) {
    const auto own = options.idm_by_vehicle.find(id);
    if (own != options.idm_by_vehicle.end()) return {own->second, id};
    if (human_index && !options.driver_idm.empty()) {
        const std::size_t driver = *human_index % options.driver_idm.size();
        return {options.driver_idm[driver], "d" + std::to_string(driver + 1)};
    }
    return {options.default_idm, "*"};
}

}  // namespace l2d
