// Shared body of the libsumo and libtraci engines. The including file has included exactly one
// of <libsumo/libsumo.h> or <libsumo/libtraci.h> (they cannot meet in one translation unit) and
// defined `namespace api` and the class name L2D_SUMO_ENGINE_CLASS.
#include "common/error.h"
#include "common/format.h"
#include "common/process.h"
#include "common/signals.h"
#include "bridge/sumo_network.h"
#include "bridge/sumo_file.h"  // first_broken_gzip_file
#include "bridge/sumocfg.h"  // declared_vtypes

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <algorithm>
#include <limits>
#include <set>
#include <atomic>
#include <unordered_map>
#include <unordered_set>

namespace l2d {
namespace {

/// How far before a scheduled stop's endPos [m] the front is aimed (RoadVehicle::scheduled_stop_m):
/// half of the 0.2 m range SUMO gives a lane stop without a startPos.
constexpr double kScheduledStopTolerance_m = 0.1;
/// Whether an engine of this translation unit's kind (libsumo, or libtraci's default connection)
/// has a simulation loaded in this process.
std::atomic<bool> g_simulation_in_use{false};
/// How far beyond its stopping distance an AV looks for a link where it must yield [m]
/// (update_yielding).
constexpr double kYieldApproach_m = 30.0;
/// How far beyond its stopping distance (vType decel) an AV looks for a person on its lane
/// (person_ahead) [m].
constexpr double kPersonApproach_m = 50.0;
/// How near [m] a leader driving against an AV's heading must be to count as oncoming (oncoming):
/// beyond a bend of a winding road a leader far ahead may point the other way too.
constexpr double kOncomingRange_m = 200.0;
/// Under sublane, a vehicle on a neighbouring lane slower than this [m/s] whose body reaches into
/// an AV's lane is its leader (own_lane_change_leader): standing or creeping across the line.
constexpr double kStraddlerSpeed_mps = 2.0;
/// The speedMode bits update_yielding adds: 1 safe speed, 2 the vType's accel, 4 its decel (with
/// the safe speed alone SUMO stopped AVs at an all-way stop in one tick: 9 ticks below -9 m/s^2 in
/// a QA run; with the three, none).
constexpr int kYieldSpeedModeBits = 1 | 2 | 4;
/// The bits for an AV queued behind a vehicle that has yet to pass the link: the safe speed only,
/// so that it may brake harder than its vType's decel for the one ahead (with the decel bit the
/// queue had rear-end collisions in the test network; without any bit an AV that came first in
/// line close to the link had no time to yield: 3 collisions of AVs in a QA grid).
constexpr int kQueuedYieldSpeedModeBits = 1;
/// How far beyond its stopping distance before the end of a lane it has to leave for its route an
/// AV is left to SUMO's own driver [m] (read_ahead): SUMO's lane-change model slows its drivers to
/// find a gap in the lane they need, which a controller's command would override.
constexpr double kLaneChangeApproach_m = 200.0;
/// The bits for an AV whose leader, as libsumo's getLeader gives it, is a junction foe
/// (junction_foe): those of the first in line, so SUMO's own driver, which knows how to pass such
/// a vehicle, drives it (hand_over). With SUMO's safe speed alone, which has no decel bound, a QA
/// review saw AVs stopped in one tick: 27.5 -> 0 m/s before a zipper merge, 7.6 -> 0 m/s in a
/// permissive left turn (and the hand-over of the first in line ended there, mid-junction).
constexpr int kJunctionFoeSpeedModeBits = kYieldSpeedModeBits;
/// How far ahead of an AV [m] a vehicle on a neighbouring lane that must change into the AV's lane
/// is let in (let_in): farther than SUMO's drivers' secure gaps at the lane limits this
/// bridge meets (36 m/s: 2 x 36 m/s x tau 1.2 s plus the braking difference stays below 100 m).
constexpr double kLetInRange_m = 100.0;
/// The least time gap [s] (SUMO's gap, which ends the AV's minGap short of the vehicle, over the
/// AV's speed) and gap [m] at which an AV lets such a vehicle in (let_in): one nearer or beside it
/// it passes, as SUMO's drivers do when they cannot fall back in time. Letting in one beside it
/// (by SUMO's own driver, a first version) ran both down to a standstill side by side at a QA
/// weave's end, which then blocked the lane for 111 s.
constexpr double kLetInMinTimeGap_s = 0.5;
constexpr double kLetInMinGap_m = 2.0;
/// SUMO's lane-change state bits (its LaneChangeAction, as getLaneChangeState returns them; the
/// same numbers as TraCI's "lane change state" documentation): wants to go left / right, for its
/// route (strategic), blocked by the follower on its left / right, and not known this step.
constexpr int kLcaLeft = 1 << 1, kLcaRight = 1 << 2, kLcaStrategic = 1 << 3;
constexpr int kLcaBlockedByLeftFollower = 1 << 10, kLcaBlockedByRightFollower = 1 << 12;
constexpr int kLcaUnknown = 1 << 30;
/// getNeighbors' mode bits: 1 the right side (0 the left), 2 leaders (0 followers).
constexpr int kNeighborsRight = 1, kNeighborsLeaders = 2;

/// std::cerr writes nothing while it lives (when `on`): its buffer is set aside and put back.
class CerrSilence {
public:
    explicit CerrSilence(bool on) : saved_(on ? std::cerr.rdbuf(nullptr) : nullptr), on_(on) {}
    ~CerrSilence() {
        if (on_) std::cerr.rdbuf(saved_);  // also clears the badbit a null buffer set
    }
    CerrSilence(const CerrSilence&) = delete;
    CerrSilence& operator=(const CerrSilence&) = delete;

private:
    std::streambuf* saved_;
    bool on_;
};

/// Sends this process's stderr to a file while SUMO loads, so that SUMO's own error text can be
/// folded into one message instead of being sprayed on the terminal.
class StderrCapture {
public:
    explicit StderrCapture(const std::string& path) : path_(path) {
        std::fflush(stderr);
        saved_ = dup(STDERR_FILENO);
        const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, STDERR_FILENO);
            ::close(fd);
        }
    }
    ~StderrCapture() { restore(); }
    void restore() {
        if (saved_ < 0) return;
        std::fflush(stderr);
        dup2(saved_, STDERR_FILENO);
        ::close(saved_);
        saved_ = -1;
    }
    /// SUMO's first error line; one that ends in ':' with the line after it (SUMO says "Error: On
    /// processing option '--x':" and the reason on the next line).
    std::string first_error() const {
        std::ifstream in(path_);
        std::string line, next;
        while (std::getline(in, line))
            if (line.find("rror") != std::string::npos) {
                if (!line.empty() && line.back() == ':' && std::getline(in, next)) {
                    const std::size_t text = next.find_first_not_of(" \t");
                    if (text != std::string::npos) line += " " + next.substr(text);
                }
                return line;
            }
        return "";
    }

private:
    std::string path_;
    int saved_ = -1;
};

}  // namespace

class L2D_SUMO_ENGINE_CLASS final : public Engine {
public:
    explicit L2D_SUMO_ENGINE_CLASS(const EngineOptions& options) : options_(options) {}
    ~L2D_SUMO_ENGINE_CLASS() override { close(); }

    void load(const ScenarioSpec& scenario) override {
        close();
        // libsumo runs one simulation per process: a second engine loading beside this one (another
        // thread, or a second engine object) would get SUMO's confusing option errors.
        bool free = false;
        if (!g_simulation_in_use.compare_exchange_strong(free, true))
            throw EngineError("SUMO: another SUMO simulation is loaded in this process (libsumo runs one per "
                              "process: close it first, or run simulations side by side as separate processes)");
        holds_process_ = true;
        scenario_ = scenario;
        speed_mode_ = options_.speed_mode >= 0 ? options_.speed_mode : scenario.speed_mode;
        // vTypes the user's files declare with the copies' prefix, loaded or still to come (SUMO
        // reads route files in steps: a review's "av_car" further down the file met the copy's name),
        // read before SUMO starts: the scan refuses a NaN vType attribute, on which SUMO hangs or
        // aborts when a vehicle of it is inserted in the first step (a review of the change).
        declared_vtypes_ = {};
        if (!scenario.sumo.sumocfg.empty()) {
            std::vector<std::string> files(scenario.sumo.sumocfg_files.begin() + (scenario.sumo.sumocfg_files.empty() ? 0 : 1),
                                           scenario.sumo.sumocfg_files.end());
            files.insert(files.end(), scenario.sumo.sumocfg_other_inputs.begin(), scenario.sumo.sumocfg_other_inputs.end());
            try {
                declared_vtypes_ = declared_vtypes(files, "av_");
            } catch (const InputError&) {
                close();  // frees the process's one simulation again
                throw;
            }
        }
        std::string what;  // what SUMO loads, for messages: the user's file, never a temporary one
        const std::vector<std::string> cmd = command_line(scenario, what);
        StderrCapture capture(options_.work_dir + "/sumo-load.log");
        try {
            start(cmd);
            loaded_ = true;
            version_ = api::Simulation::getVersion().second;
            default_car_follow_model_ = api::Simulation::getOption("carfollow.model");
            yellow_min_decel_mps2_ = parse_finite(api::Simulation::getOption("tls.yellow.min-decel")).value_or(3.0);
            refuse_sl2015_without_sublanes();
            // Vehicles departing at the first time step are inserted during the first step; that state is t = 0.
            api::Simulation::step();
            t0_s_ = api::Simulation::getTime();
            time_s_ = 0.0;
            switch_speed_mode_ = scenario.on_sumo_road() && options_.speed_mode < 0;
            junction_links_ = switch_speed_mode_ ? read_junction_links(api::Simulation::getOption("net-file")) : JunctionLinks{};
            // laneChangeMode bits 0-1: the strategic changes, without which SUMO would not change the lane.
            hand_over_lane_changes_ = switch_speed_mode_ && (options_.lane_change_mode & 3) != 0;
            dt_s_ = api::Simulation::getDeltaT();
        } catch (const Error&) {  // start's own message (--gui), or an interrupt while waiting for it
            capture.restore();
            close();
            throw;
        } catch (const std::exception& e) {
            capture.restore();
            const std::string sumo_says = capture.first_error();
            close();
            std::vector<std::string> inputs = scenario.sumo.sumocfg_files;
            inputs.insert(inputs.end(), scenario.sumo.sumocfg_other_inputs.begin(), scenario.sumo.sumocfg_other_inputs.end());
            const std::string broken = first_broken_gzip_file(inputs);
            throw EngineError("SUMO failed to load " + what + ": " + (sumo_says.empty() ? joined_lines(e.what()) : sumo_says) +
                              (broken.empty() ? "" : " (" + broken + ")"));
        }
        capture.restore();
        try {
            admit_initial_vehicles(scenario, what);
        } catch (const EngineError&) {
            close();
            throw;
        } catch (const std::exception& e) {
            close();
            throw EngineError(std::string("SUMO: ") + joined_lines(e.what()));
        }
    }

    /// A vType of SUMO's SL2015 lane-change model on a road without the sublane model
    /// (lateral-resolution unset): InputError naming the file and vType. SUMO 1.15 aborted on an
    /// assertion (MSLCM_LC2013::inform) when such vehicles met vehicles of LC2013, with or without
    /// AVs (a break-it review: exit 134, the staging folder left behind); SL2015 is the sublane
    /// model's lane changer.
    void refuse_sl2015_without_sublanes() const {
        if (api::Simulation::getOption("lateral-resolution") != "-1") return;
        for (const auto& [type, model] : declared_vtypes_.lane_change_models)
            if (model.first == "SL2015")
                throw InputError(model.second + ": vType '" + type +
                                 "': laneChangeModel SL2015 needs SUMO's sublane model, which this road does not switch on "
                                 "(SUMO aborts on an assertion when its vehicles meet others): give lateral-resolution "
                                 "(e.g. 0.8 m) in the sumocfg or --sumo-arg=--lateral-resolution=0.8, or another laneChangeModel");
    }

    double dt_s() const override { return dt_s_; }
    double time_s() const override { return time_s_; }

    void take_departures(std::vector<Departure>& out) override {
        out.insert(out.end(), departures_.begin(), departures_.end());
        departures_.clear();
    }

    void take_arrivals(std::vector<std::size_t>& out) override {
        out.insert(out.end(), arrivals_.begin(), arrivals_.end());
        arrivals_.clear();
    }

    void read_road(std::vector<RoadVehicle>& present, const RoadReads& reads) override {
        try {
            present.resize(present_.size());
            // One call a tick: most roads have no persons, and then no AV looks for one (person_ahead).
            persons_walk_ = !shared_lanes_.empty() && api::Person::getIDCount() > 0;
            std::size_t n = 0;
            for (std::size_t k = 0; k < present_.size(); ++k) {
                const std::size_t slot = present_[k];
                const std::string& id = ids_[slot];
                // A vehicle a calibrator took off the road has SUMO's INVALID_DOUBLE_VALUE as its
                // speed until its arrival is reported: it is no longer present (a break-it review's
                // calibrator gave 60 vehicles a tick at -1073741824 m/s, mean speeds of -2.7e6 m/s
                // in summary.csv, and a run with AVs ended in a ControllerError).
                const double speed_mps = api::Vehicle::getSpeed(id);
                if (speed_mps == libsumo::INVALID_DOUBLE_VALUE) continue;
                RoadVehicle& r = present[n++];
                r.slot = slot;
                // A vehicle off the lanes (parked in a parkingArea) has SUMO's INVALID_DOUBLE_VALUE
                // and INVALID_INT_VALUE here: no value, so NaN and -1 (empty cells), not -1073741824.
                const double distance_m = reads.position ? api::Vehicle::getDistance(id) : libsumo::INVALID_DOUBLE_VALUE;
                r.state.position_m = distance_m == libsumo::INVALID_DOUBLE_VALUE ? std::numeric_limits<double>::quiet_NaN()
                                                                                 : x0_m_[slot] + distance_m;
                r.state.speed_mps = speed_mps;
                r.state.accel_mps2 = accel_over_tick_mps2(id, slot, r.state.speed_mps);
                r.state.fuel_rate_mgps = api::Vehicle::getFuelConsumption(id);
                r.lane = !reads.lane ? -1 : max_lanes_ > 1 ? api::Vehicle::getLaneIndex(id) : 0;
                if (r.lane == libsumo::INVALID_INT_VALUE) r.lane = -1;
                const auto leader = api::Vehicle::getLeader(id, kLeaderLookahead_m);
                const auto it = leader.first.empty() ? slot_of_.end() : slot_of_.find(leader.first);
                if (it == slot_of_.end()) {
                    r.leader_slot = -1;
                    r.gap_m = std::numeric_limits<double>::quiet_NaN();
                } else {
                    r.leader_slot = static_cast<long long>(it->second);
                    r.gap_m = leader.second + min_gap_m_[slot];  // SUMO's gap starts at front + minGap
                    if (leader.second <= 0.0) r.gap_m = gap_inside_min_gap_m(id, leader.first, r.gap_m);
                    // Beside it (sublane), or on a SUMO road beyond the look-ahead: getLeader's
                    // distance is a least one, and a break-it review read leaders up to 1070 m
                    // ahead. A generated platoon keeps its leader (its lagging metric counts it).
                    const bool beyond = scenario_.on_sumo_road() && r.gap_m > kLeaderLookahead_m;
                    if ((sublane_ && r.gap_m < 0.0 && beside(id, leader.first)) || beyond) {
                        r.leader_slot = -1;
                        r.gap_m = std::numeric_limits<double>::quiet_NaN();
                    }
                }
                Commanded& c = commanded_[slot];
                c.on_opposite_lane = junction_links_.opposite_lanes && on_opposite_lane(id, c);
                if (c.on_opposite_lane) along_route_while_opposite(slot, r);
                last_read_[slot] = LastRead{time_s_, r.state.speed_mps, r.state.position_m};
                // Every tick anew: `present` is reused, and a stop or limit of the last tick may be gone.
                r.stop_gap_m = r.scheduled_stop_m = r.limit_gap_m = r.limit_speed_mps = r.merge_gap_m =
                    r.merge_speed_mps = r.merge_secure_gap_m = std::numeric_limits<double>::quiet_NaN();
                // Not with the sublane model, where straddling_leader keeps such a leader: with both
                // a review's sublane motorway (30 % AVs, seeds 1-10) let 4806 through instead of 5253.
                if (commanded_[slot].capped && !sublane_) keep_leaving_leader(id, commanded_[slot], r);
                if (sublane_ && commanded_[slot].capped) straddling_leader(id, slot, r);
                // The leader as it now is (straddling_leader may have replaced getLeader's).
                if (commanded_[slot].capped)
                    read_ahead(id, commanded_[slot], r, r.leader_slot >= 0 ? ids_[static_cast<std::size_t>(r.leader_slot)] : leader.first);
            }
            present.resize(n);  // never above its size before: no allocation
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: reading vehicle state failed: ") + joined_lines(e.what()));
        }
    }

    /// A vehicle's acceleration over the last tick [m/s^2]: (v - v one tick before) / dt, from the
    /// speeds read_road read; SUMO's getAcceleration when the vehicle has no speed of one tick
    /// before (its first tick). Both are the same number while SUMO's car following moves the
    /// vehicle, but SUMO's emergency stops (at a lane's end, after a collision) set the speed
    /// without the acceleration: a break-it review's AV went from 9.39 to 0 m/s in one tick with
    /// getAcceleration 0, so timeseries.csv and the AV energy had no trace of that stop.
    double accel_over_tick_mps2(const std::string& id, std::size_t slot, double speed_mps) const {
        return read_one_tick_ago(slot) ? (speed_mps - last_read_[slot].speed_mps) / dt_s_ : api::Vehicle::getAcceleration(id);
    }

    /// Whether read_road read the vehicle at the tick before this one.
    bool read_one_tick_ago(std::size_t slot) const { return std::abs(time_s_ - dt_s_ - last_read_[slot].t_s) < 1e-6; }

    /// A vehicle overtaking on an opposite-direction lane (on_opposite_lane; networks with such
    /// lanes only) as it is along its own route: getDistance there counts along the opposite lane,
    /// so a break-it review's humans had position_m jump 370 m ahead and run backwards while they
    /// passed (34 of 70 vehicles in tests/bridge/sumo_opposite), and getLeader gave a vehicle behind
    /// them. The position goes on from the last tick's by v dt (SUMO's own position update at its
    /// default Euler step; NaN without a last tick), and the vehicle has no leader there (no vehicle
    /// ahead of it in its direction on that lane). Back on its lane, getDistance is right again.
    void along_route_while_opposite(std::size_t slot, RoadVehicle& r) const {
        r.state.position_m = read_one_tick_ago(slot) ? last_read_[slot].position_m + r.state.speed_mps * dt_s_
                                                     : std::numeric_limits<double>::quiet_NaN();
        r.leader_slot = -1;
        r.gap_m = std::numeric_limits<double>::quiet_NaN();
    }

    void take_control(std::size_t slot, bool av) override {
        try {
            const std::string& id = ids_.at(slot);
            api::Vehicle::setSpeedMode(id, speed_mode_);
            if (av && scenario_.on_sumo_road()) {
                const std::string type = api::Vehicle::getTypeID(id);
                check_av_car_following(id, type);  // before its first step under the AV's speedMode
                api::Vehicle::setLaneChangeMode(id, options_.lane_change_mode);
                // The AVs' own vType (a copy of theirs) tells them apart in SUMO's outputs.
                if (av_copies_.count(type) == 0) api::Vehicle::setType(id, av_type_of(type));
                // The speedFactor SUMO drew for it as a human (normc(1, 0.1, 0.8, 1.2) on freeway and
                // ring2) would cap the AV at up to 1.2 x the lane limit, or hold it below: an AV drives
                // with its vType's mean speedFactor (1 there, the user's on --sumocfg), no random draw.
                api::Vehicle::setSpeedFactor(id, api::VehicleType::getSpeedFactor(api::Vehicle::getTypeID(id)));
                if (junction_links_.opposite_lanes) {
                    try {
                        api::Vehicle::setParameter(id, "laneChangeModel.lcOpposite", "0");
                    } catch (const std::exception&) {
                        // A lane-change model without the parameter (e.g. DK2008) does not overtake there.
                    }
                }
            }
            Commanded& c = commanded_.at(slot);
            c.capped = scenario_.on_sumo_road();
            if (c.capped) {
                c.decel_mps2 = api::Vehicle::getDecel(id);
                c.yellow_decel_mps2 =
                    std::max(std::min(yellow_min_decel_mps2_, api::Vehicle::getEmergencyDecel(id)), c.decel_mps2);
                c.speed_factor = api::Vehicle::getSpeedFactor(id);
                c.max_speed_mps = api::Vehicle::getMaxSpeed(id);
                const auto stops = api::Vehicle::getStops(id, 1);
                c.has_stops = !stops.empty();
                c.stop_speed_mps = stops.empty() ? 0.0 : stops.front().speed;
            }
        } catch (const std::out_of_range&) {
            throw InternalError("SUMO engine: take_control of unknown slot " + std::to_string(slot));
        } catch (const InputError&) {
            throw;
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: taking control of a vehicle failed: ") + joined_lines(e.what()));
        }
    }

    /// Refuses vehicle `id` as an AV when its vType's car-following model makes SUMO 1.15 abort
    /// once the bridge sets its speed (break-it reviews: exit 134, the staging folder left): EIDM
    /// under a speedMode without SUMO's safe speed (bit 0; an assertion in MSVehicle's
    /// DriveProcessItem), SmartSK under any (an assertion vNext <= vMax in MSCFModel). Human
    /// vehicles of these models drive. `type` is its vType. Throws InputError naming the file.
    void check_av_car_following(const std::string& id, const std::string& type) const {
        // The generated roads' vTypes name their model (IDM); only a user's road has vTypes that
        // take SUMO's carfollow.model option (a review of the change: freeway with
        // --sumo-arg=--carfollow.model=EIDM refused its IDM humans).
        if (scenario_.sumo.sumocfg.empty()) return;
        const auto declared = declared_vtypes_.car_follow_models.find(type);
        const std::string& model =
            declared != declared_vtypes_.car_follow_models.end() ? declared->second.first : default_car_follow_model_;
        const bool eidm = model == "EIDM" && (speed_mode_ & 1) == 0;
        if (!eidm && model != "SmartSK") return;
        const std::string where = declared != declared_vtypes_.car_follow_models.end()
                                      ? declared->second.second + ": vType '" + type + "'"
                                      : scenario_.sumo.sumocfg + ": vType '" + type + "' names no car-following model, so it "
                                        "takes SUMO's carfollow.model (from this sumocfg or --sumo-arg), " + model + ": it";
        const std::string why =
            eidm ? "SUMO 1.15 aborts (an assertion in MSVehicle) when it sets an EIDM vehicle's speed without its safe-speed "
                   "check, which the AVs' speedMode " + std::to_string(speed_mode_) +
                       " leaves to the controller; choose the AVs among other vTypes (--av-type, --av-ids) or give "
                       "--av-speed-mode 25 (24 with SUMO's safe speed, which then caps the controller's command)"
                 : "SUMO 1.15 aborts (an assertion in MSCFModel) when it sets a SmartSK vehicle's speed, under any speedMode; "
                   "choose the AVs among other vTypes (--av-type, --av-ids)";
        throw InputError(where + " drives carFollowModel " + model + ", and vehicle '" + id + "' of it is an AV: " + why);
    }

    void command_speed(std::size_t slot, double speed_mps) override {
        try {
            const std::string& id = ids_[slot];
            if (commanded_[slot].sumo_drives) return;  // SUMO's own driver (read_ahead)
            // On a SUMO road a commanded vehicle keeps SUMO's allowed speed: min(its vType's maxSpeed,
            // lane limit x its speedFactor; an AV's is its vType's mean, take_control). This is the only cap: SUMO 1.15 applies neither to a setSpeed
            // under speedMode 24 (measured: 45 m/s commanded and driven, maxSpeed 15, lane limit 33.33).
            // Above that speed (inserted as a faster human, or a lower limit ahead) the cap comes
            // down at the vType's decel [m/s^2], not in one tick.
            if (commanded_[slot].capped) {
                speed_mps = ramp_down(id, slot, speed_mps, api::Vehicle::getAllowedSpeed(id));
                // Behind a queue at a yield link, toward SUMO's follow speed (queued_bits_now).
                speed_mps = ramp_down(id, slot, speed_mps, commanded_[slot].queue_bound_mps);
            }
            api::Vehicle::setSpeed(id, speed_mps);
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: setSpeed failed: ") + joined_lines(e.what()));
        }
    }

    /// `speed_mps` [m/s] held at or below `bound_mps`, coming down to it from the vehicle's speed no
    /// faster than its vType's decel (NaN bound: no bound). The speed is the one read_road read
    /// this tick (SUMO's, when read_road has not read it: a caller that commands without reading).
    double ramp_down(const std::string& id, std::size_t slot, double speed_mps, double bound_mps) const {
        if (!(speed_mps > bound_mps)) return speed_mps;
        const double now_mps = last_read_[slot].t_s == time_s_ ? last_read_[slot].speed_mps : api::Vehicle::getSpeed(id);
        return std::min(speed_mps, std::max(bound_mps, now_mps - commanded_[slot].decel_mps2 * dt_s_));
    }

    void step() override {
        try {
            {
                // SUMO writes every warning to std::cerr as well as to --error-log (a break-it
                // review: 18 teleport warnings flooded the terminal of a jammed scenario, where the
                // run promises them in sumo/warnings.log with one line saying how many): cerr is
                // silent while SUMO steps when there is a log (a pointer swap, no allocation).
                const CerrSilence silence(!options_.error_log.empty());
                api::Simulation::step();
            }
            // SUMO's clock has 1 ms resolution: drop the rounding noise of the subtraction.
            time_s_ = std::round((api::Simulation::getTime() - t0_s_) * 1e6) / 1e6;
            collided_.clear();
            // getCollisions allocates (it returns strings); it is cheap when there are none.
            for (const auto& c : api::Simulation::getCollisions()) {
                auto it = slot_of_.find(c.collider);
                if (it != slot_of_.end()) collided_.push_back(it->second);
            }
            note_arrivals();
            note_departures();
            note_teleports();
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: step failed at t = ") + std::to_string(time_s_) + " s: " + joined_lines(e.what()));
        }
    }

    void collisions(std::vector<std::size_t>& followers) override {
        followers.insert(followers.end(), collided_.begin(), collided_.end());
    }

    bool departures_due() const override {
        try {
            return api::Simulation::getMinExpectedNumber() > static_cast<int>(present_.size());
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: ") + joined_lines(e.what()));
        }
    }
    bool network_empty() const override {
        try {
            return present_.empty() && api::Simulation::getMinExpectedNumber() == 0;
        } catch (const std::exception& e) {
            throw EngineError(std::string("SUMO: ") + joined_lines(e.what()));
        }
    }
    int max_lanes() const override { return max_lanes_; }
    bool has_fuel_model() const override { return true; }
    std::string name() const override { return options_.gui ? "sumo-gui" : "sumo"; }
    std::string version() const override { return version_; }
    std::vector<std::string> road_files() const override { return road_files_; }

    void close() override {
        if (loaded_) {
            loaded_ = false;
            try {
                api::Simulation::close();
            } catch (const std::exception&) {
                // Closing a simulation that failed to load throws in some states; nothing is left to free.
            }
        }
        reap_gui(kGuiQuitWait_s);
        if (holds_process_) {
            holds_process_ = false;
            g_simulation_in_use = false;
        }
    }

private:
    /// SUMO's command line for `scenario` (a generated road's network is written and built first);
    /// sets `what` to what SUMO loads, for messages.
    std::vector<std::string> command_line(const ScenarioSpec& scenario, std::string& what) {
        // SUMO's programs look their XML schemas up under SUMO_HOME; Debian installs them here.
        setenv("SUMO_HOME", "/usr/share/sumo", 0);
        std::vector<std::string> cmd{binary()};
        if (!scenario.sumo.sumocfg.empty()) {
            cmd.insert(cmd.end(), {"-c", scenario.sumo.sumocfg});
            what = scenario.sumo.sumocfg;
            road_files_.clear();
        } else {
            if (scenario.on_sumo_road()) {
                files_ = write_sumo_road_sources(scenario, options_.work_dir);
            } else {
                files_ = write_network_sources(scenario, options_.work_dir);
                write_routes(scenario, files_);
            }
            build_network(files_);
            cmd.insert(cmd.end(), {"-n", files_.network, "-r", files_.routes, "--begin", "0"});
            what = "scenario '" + scenario.name + "'";
            road_files_ = {files_.network, files_.routes};
        }
        char dt_text[32];
        std::snprintf(dt_text, sizeof dt_text, "%.9g", options_.requested_dt_s);
        cmd.insert(cmd.end(), {"--step-length", dt_text, "--collision.action", "warn", "--collision.mingap-factor", "0",
                               "--seed", std::to_string(options_.seed)});
        // The run's defaults that an extra argument (run --sumo-arg) may set instead: SUMO refuses an
        // option given twice ("A value for the option 'time-to-teleport' was already set", a review:
        // --sumo-arg=--time-to-teleport=300 on the freeway failed to load).
        const auto unless_given = [&](const char* name, const char* value) {
            const std::string option = std::string("--") + name;
            for (const auto& arg : options_.extra_args)
                if (arg == option || arg.rfind(option + "=", 0) == 0) return;
            cmd.insert(cmd.end(), {option, value});
        };
        unless_given("no-step-log", "true");
        unless_given("duration-log.disable", "true");
        if (options_.error_log.empty()) cmd.insert(cmd.end(), {"--no-warnings", "true"});
        else cmd.insert(cmd.end(), {"--error-log", options_.error_log});
        // Teleports would hide jams and collisions; a user's own configuration keeps its setting, and
        // --sumo-arg=--time-to-teleport=SECONDS sets one on the generated roads.
        if (scenario.sumo.sumocfg.empty()) unless_given("time-to-teleport", "-1");
        if (!options_.fcd_output.empty()) cmd.insert(cmd.end(), {"--fcd-output", options_.fcd_output});
        if (options_.gui) cmd.insert(cmd.end(), {"--start", "--quit-on-end"});
        cmd.insert(cmd.end(), options_.extra_args.begin(), options_.extra_args.end());
        return cmd;
    }

    /// After SUMO's first step: the road's state reset, and the vehicles present at t = 0 admitted
    /// (a generated single lane: every vehicle, its lead and AVs at their initial speed).
    void admit_initial_vehicles(const ScenarioSpec& scenario, const std::string& what) {
        slot_of_.clear();
        ids_.clear();
        x0_m_.clear();
        min_gap_m_.clear();
        last_read_.clear();
        present_.clear();
        departures_.clear();
        arrivals_.clear();
        av_type_of_.clear();
        av_copies_.clear();
        max_lanes_ = 1;
        for (const std::string& edge : api::Edge::getIDList())
            if (edge.empty() || edge[0] != ':') max_lanes_ = std::max(max_lanes_, api::Edge::getLaneNumber(edge));
        // Not with SUMO's sublane model (--lateral-resolution): its lane-change states and neighbours
        // differ, and a QA review saw collisions there with the rule that it did not see without it.
        sublane_ = scenario.on_sumo_road() && max_lanes_ > 1 && api::Simulation::getOption("lateral-resolution") != "-1";
        cooperate_ = switch_speed_mode_ && max_lanes_ > 1 && !sublane_;
        lanes_across_.clear();
        if (sublane_)
            for (const std::string& edge : api::Edge::getIDList()) {
                if (edge.empty() || edge[0] == ':') continue;
                double right_m = 0.0;
                for (int k = 0; k < api::Edge::getLaneNumber(edge); ++k) {
                    const std::string lane = edge + "_" + std::to_string(k);
                    const double width_m = api::Lane::getWidth(lane);
                    lanes_across_[lane] = {right_m + width_m / 2.0, width_m / 2.0, edge, k};
                    right_m += width_m;
                }
            }
        shared_lanes_.clear();
        leads_to_.clear();
        internal_between_.clear();
        if (switch_speed_mode_)
            for (const std::string& edge : api::Edge::getIDList()) {
                if (edge.empty() || edge[0] == ':') continue;
                for (int k = 0; k < api::Edge::getLaneNumber(edge); ++k) {
                    const std::string lane = edge + "_" + std::to_string(k);
                    const std::vector<std::string> allowed = api::Lane::getAllowed(lane);
                    const bool walkers = allowed.empty() || std::find(allowed.begin(), allowed.end(), "pedestrian") != allowed.end();
                    if (walkers && allowed.size() != 1) shared_lanes_.insert(lane);  // not a sidewalk
                }
            }
        if (!scenario.on_sumo_road()) {
            const int inserted = api::Vehicle::getIDCount();
            if (inserted != static_cast<int>(scenario.size()))
                throw EngineError("SUMO inserted " + std::to_string(inserted) + " of " +
                                  std::to_string(scenario.size()) + " vehicles at t = 0 (" + what + ")");
            for (std::size_t i = 0; i < scenario.size(); ++i) admit(scenario.vehicles[i].id, scenario.vehicles[i].position_m);
            for (std::size_t i = 0; i < scenario.size(); ++i)
                if (scenario.vehicles[i].role != Role::Human) api::Vehicle::setSpeed(scenario.vehicles[i].id, scenario.vehicles[i].speed_mps);
        } else {
            note_departures();
        }
    }

    /// How long a SUMO started for --gui may run without accepting the TraCI connection. sumo-gui
    /// opens its port once the network is loaded, so this allows for a large network; a program
    /// that exits (a broken binary, a failed load) is noticed within kGuiPoll_s instead.
    static constexpr double kGuiConnectTimeout_s = 30.0;
    static constexpr double kGuiPoll_s = 0.05;
    static constexpr double kGuiQuitWait_s = 5.0;  ///< after close, before the GUI is killed

    void start(const std::vector<std::string>& cmd) {
#ifdef LIBTRACI
        if (options_.gui) {
            start_gui(cmd);
            return;
        }
#endif
        api::Simulation::start(cmd);
    }

#ifdef LIBTRACI
    /// Starts SUMO as our own child (not libtraci's start, which runs it through a shell in the
    /// background, retries the connection for 60 s whatever happened to it and then dies of
    /// SIGPIPE) and connects to it, failing at once, with its reason, when it exits first.
    void start_gui(std::vector<std::string> cmd) {
        // A GUI closed by the user, or gone, makes the next write to its socket raise SIGPIPE,
        // which would end the run without a word; ignored, the write fails and is reported.
        signal(SIGPIPE, SIG_IGN);
        const std::string program = cmd.front();
        const int port = free_local_port();
        cmd.insert(cmd.end(), {"--remote-port", std::to_string(port)});
        const std::string log = options_.work_dir + "/sumo-gui.log";
        gui_pid_ = start_process(ProcessSpec(cmd, log));
        const auto started = std::chrono::steady_clock::now();
        for (;;) {
            if (interrupt_signal()) {  // SIGINT/SIGTERM/SIGHUP while waiting: end as the run's loop would
                reap_gui(0.0);
                throw_if_interrupted();
            }
            int status = 0;
            if (waitpid(gui_pid_, &status, WNOHANG) == gui_pid_) {
                gui_pid_ = -1;
                const ProcessStatus st = process_status(status);
                const std::string says = first_error_line(log);
                throw EngineError("--gui: " + program +
                                  (st.code() == 127 ? std::string(" could not be started") :
                                   st.signal ? " was killed by signal " + std::to_string(st.signal)
                                             : " exited with status " + std::to_string(st.exit_code)) +
                                  " before accepting the TraCI connection" + (says.empty() ? "" : " (" + says + ")"));
            }
            try {
                api::Simulation::init(port, 0);  // one attempt
                return;
            } catch (const std::exception&) {
                // not listening yet
            }
            const double waited_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            if (waited_s > kGuiConnectTimeout_s) {
                reap_gui(0.0);
                throw EngineError("--gui: " + program + " did not accept the TraCI connection within " +
                                  format_number(kGuiConnectTimeout_s) + " s");
            }
            usleep(static_cast<useconds_t>(kGuiPoll_s * 1e6));
        }
    }

    /// A TCP port on the loopback that nobody listens on now (the kernel's choice).
    static int free_local_port() {
        const int fd = socket(AF_INET, SOCK_STREAM, 0);
        if (fd < 0) throw InternalError("--gui: socket: " + std::string(std::strerror(errno)));
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        addr.sin_port = 0;
        socklen_t len = sizeof addr;
        const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                        getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
        const int saved = errno;
        ::close(fd);
        if (!ok) throw InternalError("--gui: no free local port: " + std::string(std::strerror(saved)));
        return ntohs(addr.sin_port);
    }
#endif

    /// Waits up to `wait_s` for the GUI child to quit (it does on close, --quit-on-end), then kills it.
    void reap_gui(double wait_s) {
        if (gui_pid_ <= 0) return;
        const auto started = std::chrono::steady_clock::now();
        int status = 0;
        while (waitpid(gui_pid_, &status, WNOHANG) == 0) {
            if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() >= wait_s) {
                kill(gui_pid_, SIGKILL);
                waitpid(gui_pid_, &status, 0);
                break;
            }
            usleep(10000);
        }
        gui_pid_ = -1;
    }

    std::string binary() const {
        if (!options_.sumo_binary.empty()) return options_.sumo_binary;
        return options_.gui ? "sumo-gui" : "sumo";
    }

    /// Copies vType `type` to `av_type`, the AVs' own (once per type, at the first take-over). On
    /// freeway and ring2 the humans' vType is ours, its maxSpeed their v0 (40 m/s, or an --idm-params
    /// '*' row's), and would cap the AVs through command_speed: the copy gets kCommandedMaxSpeed_mps,
    /// leaving the lane limit x the type's mean speedFactor as their cap. The type, not Vehicle::setMaxSpeed, which
    /// gives each AV a singular vType "av_human@ID" in SUMO's outputs. A user's vType (--sumocfg) is
    /// copied as it is: its maxSpeed is the user's choice and caps the AVs.
    /// The copy acts every step: its actionStepLength is the step length when the type's is
    /// longer (a vType's or the sumocfg's default.action-step-length). The bridge commands an AV
    /// each tick, and SUMO's own decisions for it (lane changes; its driver when it drives the AV)
    /// came only every action step: a break-it review's AVs of actionStepLength 1 s on a 0.1 s
    /// step stood at the end of a dead lane ("emergency stop at the end of lane"), one braking from
    /// 3.1 m/s to 0 in one tick, where SUMO's own drivers of that vType changed lanes in time.
    void make_av_type(const std::string& type, const std::string& av_type) {
        api::VehicleType::copy(type, av_type);
        if (scenario_.sumo.sumocfg.empty())
            api::VehicleType::setMaxSpeed(av_type, std::max(kCommandedMaxSpeed_mps, api::VehicleType::getMaxSpeed(type)));
        if (api::VehicleType::getActionStepLength(av_type) > dt_s_ + 1e-9)
            api::VehicleType::setActionStepLength(av_type, dt_s_, true);
    }

    /// The AVs' copy of vType `type`, made at its first use: "av_<type>", or, when the user's files
    /// already have a vType of that name, "av_<type>_2", "_3", ... (a break-it review's routes had
    /// both "car" and "av_car": the copy failed, "could not add type av_car", and the run with it).
    const std::string& av_type_of(const std::string& type) {
        const auto known = av_type_of_.find(type);
        if (known != av_type_of_.end()) return known->second;
        const std::vector<std::string> taken = api::VehicleType::getIDList();
        const auto is_taken = [&](const std::string& n) {
            return declared_vtypes_.prefixed_ids.count(n) > 0 || std::find(taken.begin(), taken.end(), n) != taken.end();
        };
        std::string name = "av_" + type;
        for (int k = 2; is_taken(name); ++k) name = "av_" + type + "_" + std::to_string(k);
        make_av_type(type, name);
        av_copies_.insert(name);
        return av_type_of_.emplace(type, name).first->second;
    }

    /// A vehicle the bridge commands on a SUMO road (take_control): its command is capped at SUMO's
    /// allowed speed, and its vType's figures are read once for the cap and the road ahead.
    struct Commanded {
        bool capped = false;
        double decel_mps2 = 0.0;     ///< its vType's decel: how fast the cap comes down [m/s^2]
        /// The braking it stops for a yellow light with [m/s^2]: as SUMO's drivers, its decel but at
        /// least tls.yellow.min-decel (3 by default), at most its emergencyDecel (MSVehicle's stopDecel).
        double yellow_decel_mps2 = 0.0;
        double speed_factor = 1.0;   ///< the limit ahead times this is its allowed speed there
        double max_speed_mps = 0.0;  ///< its vType's maxSpeed [m/s]
        int yield_bits = 0;          ///< the speedMode bits update_yielding added (0: none)
        int hand_over_bits = 0;      ///< the speedMode bits hand_over added while SUMO drives (0: none)
        bool has_stops = false;      ///< a scheduled stop is still ahead (read_scheduled_stop)
        double stop_speed_mps = 0.0; ///< the next stop's speed as last read: > 0 a waypoint [m/s]
        bool sumo_drives = false;    ///< SUMO's own driver drives it, no setSpeed (hand_over)
        bool letting_in = false;     ///< it lets a neighbour in, until that one is in its lane (let_in)
        bool on_opposite_lane = false;   ///< this tick: on an opposite-direction lane (read_road)
        /// This tick: SUMO's follow speed [m/s] it brakes toward before the queued bits come on
        /// (queued_bits_now); NaN when none.
        double queue_bound_mps = std::numeric_limits<double>::quiet_NaN();
        std::vector<std::string> route;  ///< its route's edges, as last read (on_opposite_lane)
        long long leader_slot = -1;      ///< its leader at the last tick (keep_leaving_leader)
    };

    /// RoadVehicle::stop_gap_m and the lower limit ahead of a commanded vehicle. The stop is the
    /// nearer of the next traffic light when it shows red ('r', 'R', red-yellow 'u') or yellow ('y',
    /// 'Y') with room to stop at the braking SUMO's drivers stop for it with (v^2 / (2 yellow_decel)
    /// below its distance: a review's AV of decel 0.5 m/s^2 went on at a yellow 8 m before the line at
    /// 17.5 m/s, eased off and was stopped by the red in a tick, where SUMO's drivers of its vType had
    /// stopped for the yellow at up to 3 m/s^2), and the end
    /// of the current lane when the route goes on from another lane of the edge (bestLaneOffset != 0:
    /// the length that can be driven on this lane minus the position on it). The limits are those of
    /// the lanes that follow the current one on the route (its continuationLanes; inside a junction
    /// those of the next edge), each its allowed speed v_lim (limit x speedFactor, at most maxSpeed)
    /// at distance d; the one kept has the lowest v_lim^2 + 2 decel d, i.e. the lowest speed from
    /// which braking at the vType's decel meets it. Everything within the look-ahead only.
    ///
    /// A leader (leader_id) that is a junction foe is taken out of r (no leader), and SUMO's own
    /// driver drives the AV while it is there (junction_foe, update_yielding, hand_over).
    void read_ahead(const std::string& id, Commanded& c, RoadVehicle& r, const std::string& leader_id) {
        const double v = r.state.speed_mps;
        double stop = std::numeric_limits<double>::infinity();
        const auto lights = api::Vehicle::getNextTLS(id);
        if (!lights.empty()) {
            const auto& next = lights.front();
            const char light = next.state;
            const bool red = light == 'r' || light == 'R' || light == 'u';
            const bool yellow = light == 'y' || light == 'Y';
            if (red || (yellow && v * v / (2.0 * c.yellow_decel_mps2) < next.dist)) stop = std::min(stop, next.dist);
        }
        // A permissive green ('g': go, yielding to the oncoming and crossing traffic) ahead.
        double yield_m = !lights.empty() && lights.front().state == 'g' ? lights.front().dist
                                                                          : std::numeric_limits<double>::infinity();
        const std::string lane = api::Vehicle::getLaneID(id);
        const double on_lane_m = api::Vehicle::getLanePosition(id);
        // Inside a junction (an internal lane, ':...') SUMO gives the best lanes of the next edge.
        const bool internal = !lane.empty() && lane.front() == ':';
        // A leader inside a junction other than on the AV's own lane: a junction foe unless its lane
        // is on the AV's way (junction_foe; read only for an AV that may be handed to SUMO's driver).
        const std::string leader_lane =
            r.leader_slot >= 0 && switch_speed_mode_ ? api::Vehicle::getLaneID(leader_id) : std::string();
        const bool leader_in_junction = !leader_lane.empty() && leader_lane.front() == ':' && leader_lane != lane;
        bool foe = false;
        bool leave_lane_soon = false;  // within kLaneChangeApproach_m + stopping distance of a lane end it must leave
        for (const auto& best : api::Vehicle::getBestLanes(id)) {
            if (internal ? best.bestLaneOffset != 0 : best.laneID != lane) continue;
            foe = leader_in_junction && junction_foe(lane, internal, best.continuationLanes, leader_lane) &&
                  !(c.has_stops && on_way_past_stop_edge(id, lane, best.continuationLanes, leader_lane));
            // The lane sequence ends before the route's last edge: on this edge's other lane
            // (bestLaneOffset), or beyond it (lanes_end_before_route; getBestLanes' length is no
            // distance there, and inside a junction its offset is 0).
            // Or the lanes it may drive end before those listed (usable_sequence_ends).
            double lane_end_m = best.bestLaneOffset != 0 || usable_sequence_ends(on_lane_m, internal, best)
                                    ? best.length - on_lane_m
                                    : std::numeric_limits<double>::infinity();
            // Not with the sublane model: there it cut a review's motorway (30 % AVs, seeds 1-10)
            // from 5253 to 4209 vehicles through.
            if (best.bestLaneOffset == 0 && !sublane_ && lanes_end_before_route(id, c, best.continuationLanes))
                lane_end_m = continuation_end_m(lane, on_lane_m, best.continuationLanes, internal);
            if (lane_end_m <= kLeaderLookahead_m) {
                stop = std::min(stop, lane_end_m);
                leave_lane_soon = lane_end_m <= v * v / (2.0 * c.decel_mps2) + kLaneChangeApproach_m;
            }
            if (!internal && must_yield(lane, best.continuationLanes))
                yield_m = std::min(yield_m, api::Lane::getLength(lane) - on_lane_m);
            read_limit_ahead(c, r, lane, on_lane_m, internal, best.continuationLanes);
            break;
        }
        if (stop <= kLeaderLookahead_m) r.stop_gap_m = std::max(0.0, stop);
        if (c.has_stops) read_scheduled_stop(id, c, r);
        if (foe) {
            r.leader_slot = -1;
            r.gap_m = std::numeric_limits<double>::quiet_NaN();
        }
        const bool near = v * v / (2.0 * c.decel_mps2) + kYieldApproach_m >= yield_m;
        int near_bits = !near                                                              ? 0
                        : first_in_line(r, yield_m, lane, on_lane_m, internal, leader_lane) ? kYieldSpeedModeBits
                                                                                            : kQueuedYieldSpeedModeBits;
        c.queue_bound_mps = std::numeric_limits<double>::quiet_NaN();
        if (near_bits == kQueuedYieldSpeedModeBits && !internal && c.yield_bits != kQueuedYieldSpeedModeBits)
            near_bits = queued_bits_now(id, c, r, leader_id);
        update_yielding(id, c, near_bits | (foe ? kJunctionFoeSpeedModeBits : 0), internal);
        const bool opposite = junction_links_.opposite_lanes && !internal &&
                              (c.on_opposite_lane ||
                               (!leader_id.empty() && r.gap_m < kOncomingRange_m && oncoming(id, leader_id)));
        const bool person = persons_walk_ && person_ahead(id, c, lane, on_lane_m, v, internal);
        hand_over(id, c, c.yield_bits == kYieldSpeedModeBits || lane_end_hand_over(id, c, r, leader_id, leave_lane_soon) ||
                             opposite || person);
        if (cooperate_) {
            if (c.sumo_drives)
                c.letting_in = false;  // SUMO's own driver lets vehicles in; a stale flag would skip the blocked check later
            else
                let_in(id, c, r);
        }
    }

    /// Whether the vehicle drives on an opposite-direction lane, overtaking through the oncoming
    /// traffic: its edge is not its route's edge at its route index (the route read again once
    /// before saying so, in case it was rerouted). There getLeader looks along the opposite lane's
    /// direction: a break-it review's AV overtaking a truck got a car behind it driving away as its
    /// leader and accelerated head-on into an oncoming truck (idm_sumo, 30 % AVs, seeds 9-12: 4 / 3 /
    /// 1 / 3 collisions, humans alone none). SUMO's own driver, which knows how to pass and when to
    /// return, drives it there (hand_over).
    static bool on_opposite_lane(const std::string& id, Commanded& c) {
        const std::string road = api::Vehicle::getRoadID(id);
        if (road.empty() || road.front() == ':') return false;  // inside a junction, or off the lanes
        const int index = api::Vehicle::getRouteIndex(id);
        return !on_route_at(id, c, index, road);
    }

    /// Whether `road` is the vehicle's route edge at `index` (getRouteIndex), c.route read again
    /// first when it is not (not read yet, or rerouted since): on_opposite_lane, person_ahead.
    static bool on_route_at(const std::string& id, Commanded& c, int index, const std::string& road) {
        const auto at = [&] {
            return index >= 0 && static_cast<std::size_t>(index) < c.route.size() && c.route[static_cast<std::size_t>(index)] == road;
        };
        if (at()) return true;
        c.route = api::Vehicle::getRoute(id);
        return at();
    }

    /// A leader that changed lanes while its rear still reached back beyond the start of its new
    /// lane (a lane change just after a junction) stays the vehicle's leader, at the gap to its rear
    /// along the vehicle's route (getDrivingDistance to its front less its length), while that is
    /// nearer than the leader getLeader gives now: getLeader dropped it at once, and break-it
    /// reviews' AVs accelerated into its rear still standing in the junction (SUMO's game networks
    /// "highway" and "A10KW": 2 and 1 collisions at 30 and 10 % AVs, humans alone none).
    void keep_leaving_leader(const std::string& id, Commanded& c, RoadVehicle& r) const {
        const long long previous = c.leader_slot;
        c.leader_slot = r.leader_slot;
        if (previous < 0 || previous == r.leader_slot ||
            !std::binary_search(present_.begin(), present_.end(), static_cast<std::size_t>(previous)))
            return;
        const std::string& other = ids_[static_cast<std::size_t>(previous)];
        const double length_m = api::Vehicle::getLength(other);
        const double on_lane_m = api::Vehicle::getLanePosition(other);
        // Off the lanes (teleporting, parked: INVALID_DOUBLE_VALUE), or its rear on its lane.
        if (on_lane_m == libsumo::INVALID_DOUBLE_VALUE || on_lane_m < 0.0 || on_lane_m >= length_m) return;
        const int lane_index = api::Vehicle::getLaneIndex(other);
        const std::string road = api::Vehicle::getRoadID(other);
        if (lane_index < 0 || road.empty()) return;
        const double to_front_m = api::Vehicle::getDrivingDistance(id, road, on_lane_m, lane_index);
        if (to_front_m == libsumo::INVALID_DOUBLE_VALUE || !std::isfinite(to_front_m) || to_front_m <= 0.0) return;
        const double gap_m = to_front_m - length_m;
        if (r.leader_slot >= 0 && !(gap_m < r.gap_m)) return;
        r.leader_slot = previous;
        r.gap_m = gap_m;
        c.leader_slot = previous;
    }

    /// RoadVehicle::limit_gap_m and limit_speed_mps (read_ahead): of the lanes `continuation` lists
    /// (getBestLanes' continuationLanes: the current lane first, or inside a junction the next
    /// edge's) and the junction-internal lanes between them (internal_lanes_between, which
    /// getBestLanes leaves out), within the look-ahead, the one with the lowest v_lim^2 + 2 decel d.
    /// A break-it review: AVs took a 90-degree turn (internal lane limit 3.9 m/s) at 21-25 m/s, the
    /// humans at 3.4-4.4, since the turn's limit was not read ahead and on the turn the cap came
    /// down only at the vType's decel (ramp_down); on a 4 x 4 grid 7.5 % of AV samples on slow
    /// turns were above 1.3 x their limit + 0.5 m/s.
    void read_limit_ahead(const Commanded& c, RoadVehicle& r, const std::string& lane, double on_lane_m, bool internal,
                          const std::vector<std::string>& continuation) const {
        double lowest_mps2 = std::numeric_limits<double>::infinity();  // of v_lim^2 + 2 decel d
        // To the start of the lane considered (the current lane first, or the next lane inside a junction).
        double ahead_m = internal ? api::Lane::getLength(lane) - on_lane_m : -on_lane_m;
        const auto consider = [&](const std::string& next) {
            if (ahead_m > 0) {
                const double allowed_mps = std::min(c.max_speed_mps, api::Lane::getMaxSpeed(next) * c.speed_factor);
                const double envelope_mps2 = allowed_mps * allowed_mps + 2.0 * c.decel_mps2 * ahead_m;
                if (envelope_mps2 < lowest_mps2) {
                    lowest_mps2 = envelope_mps2;
                    r.limit_gap_m = ahead_m;
                    r.limit_speed_mps = allowed_mps;
                }
            }
            ahead_m += api::Lane::getLength(next);
        };
        const std::string* previous = internal ? &lane : nullptr;  // the lane before `next`
        for (const std::string& next : continuation) {
            if (next.empty()) continue;  // a lane the list leaves out
            if (previous != nullptr)
                for (const std::string& between : internal_lanes_between(*previous, next))
                    if (ahead_m <= kLeaderLookahead_m) consider(between);
            if (ahead_m > kLeaderLookahead_m) break;
            consider(next);
            previous = &next;
        }
    }

    /// The junction-internal lanes SUMO drives from `from` (a normal lane, or an internal lane the
    /// vehicle is on) to the normal lane `to` that follows it, in order, `from` itself not among
    /// them (JunctionLinks::internal_path, read from the network file; none without it, as under a
    /// user's --av-speed-mode). Cached: the per-tick path allocates once per pair.
    const std::vector<std::string>& internal_lanes_between(const std::string& from, const std::string& to) const {
        auto& of_lane = internal_between_[from];  // allocates once per lane
        if (const auto it = of_lane.find(to); it != of_lane.end()) return it->second;
        return of_lane.emplace(to, junction_links_.internal_path(from, to)).first->second;
    }

    /// Whether the vehicle may not drive all the lanes getBestLanes lists for its lane (`best`,
    /// on normal lane `lane` at `on_lane_m` [m]), within the look-ahead: the lane allows no
    /// continuation though no lane of the edge is better (offset 0), or the listed lanes' lengths
    /// add up to more than the list's length (getBestLanes counts only the lanes the vehicle may
    /// use). Both after a rerouter's closingLaneReroute closed a lane ahead, the route finding no
    /// way round. SUMO's drivers
    /// stop at the end of the last lane they may use; a break-it review's AVs drove up to it at 16
    /// and 20 m/s and SUMO stopped them there in one tick (-160, -200 m/s^2). Libsumo calls only
    /// when the list's end is within the look-ahead.
    bool usable_sequence_ends(double on_lane_m, bool internal, const libsumo::TraCIBestLanesData& best) const {
        if (internal || best.bestLaneOffset != 0 || !(best.length - on_lane_m <= kLeaderLookahead_m)) return false;
        if (!best.allowsContinuation) return true;
        double listed_m = 0.0;
        for (const std::string& next : best.continuationLanes)
            if (!next.empty()) listed_m += lane_length_m(next);
        return listed_m > best.length + kScheduledStopTolerance_m;
    }

    /// A lane's length [m], cached (lengths do not change; the diff review: usable_sequence_ends
    /// asked libsumo for every listed lane every tick within the look-ahead of a list's end).
    double lane_length_m(const std::string& lane) const {
        if (const auto it = lane_lengths_m_.find(lane); it != lane_lengths_m_.end()) return it->second;
        return lane_lengths_m_.emplace(lane, api::Lane::getLength(lane)).first->second;
    }

    /// Whether the lanes a vehicle drives without a lane change (`continuation`, getBestLanes'
    /// continuationLanes of its lane) end on another edge than its route's last: the route then
    /// goes on from another lane (c.route, read once and again before saying so, in case of a
    /// reroute), unless the last lane has a link onto the route's next edge (the list stops at
    /// getBestLanes' look-ahead and at a stop's edge; a review of this change). A break-it
    /// review's 8 m edge, whose right lane leads off the route: AVs reached it at 13.9 m/s, one
    /// 0.5 s tick before its end, and SUMO stopped them there in that tick; inside the junction
    /// before it getBestLanes gave the next edge's lane with offset 0, and they accelerated.
    bool lanes_end_before_route(const std::string& id, Commanded& c, const std::vector<std::string>& continuation) const {
        const std::string* last = nullptr;
        for (const std::string& lane : continuation)
            if (!lane.empty()) last = &lane;
        if (last == nullptr || last->front() == ':') return false;
        const std::size_t cut = last->rfind('_');
        const auto ends_at = [&](const std::string& edge) { return last->compare(0, cut, edge) == 0 && edge.size() == cut; };
        // The usual case, without a libsumo call: the lanes reach the route's last edge.
        if (!c.route.empty() && ends_at(c.route.back())) return false;
        const auto ends_early = [&] {
            if (c.route.empty() || ends_at(c.route.back())) return false;
            // getBestLanes stops its list after some edges (its look-ahead) and at a stop's edge:
            // an end only if that last lane has no link onto the route's next edge.
            const int index = api::Vehicle::getRouteIndex(id);
            for (std::size_t k = index < 0 ? 0 : static_cast<std::size_t>(index); k + 1 < c.route.size(); ++k)
                if (ends_at(c.route[k])) return !lane_leads_to(*last, c.route[k + 1]);
            return false;  // its edge is not on the route as read: no end claimed
        };
        if (c.route.empty()) c.route = api::Vehicle::getRoute(id);
        if (!ends_early()) return false;
        c.route = api::Vehicle::getRoute(id);  // rerouted since it was read?
        return ends_early();
    }

    /// Whether `lane` has a link onto a lane of `edge` (cached: links do not change during a run).
    /// Looked up without building a string (a key "<lane> <edge>" was one allocation a tick per AV).
    /// From the network file's connections when it has internal lanes (JunctionLinks::via): libsumo's
    /// Lane::getLinks checks each link's isOpen with a waiting time of 0, on which Debian's SUMO
    /// aborts at an all-way stop with a foe approaching (internal_path); Lane::getLinks only for a
    /// network without internal lanes.
    bool lane_leads_to(const std::string& lane, const std::string& edge) const {
        auto& of_lane = leads_to_[lane];  // allocates once per lane
        const auto it = of_lane.find(edge);
        if (it != of_lane.end()) return it->second;
        bool leads = false;
        if (!junction_links_.via.empty()) {
            const std::string prefix = lane + " " + edge + "_";
            for (const auto& entry : junction_links_.via)
                leads = leads || (entry.first.rfind(prefix, 0) == 0 &&
                                  entry.first.find_first_not_of("0123456789", prefix.size()) == std::string::npos);
            of_lane.emplace(edge, leads);
            return leads;
        }
        for (const auto& link : api::Lane::getLinks(lane)) {
            const std::size_t cut = link.approachedLane.rfind('_');
            leads = leads || (cut != std::string::npos && link.approachedLane.compare(0, cut, edge) == 0 && edge.size() == cut);
        }
        of_lane.emplace(edge, leads);
        return leads;
    }

    /// The distance [m] from a front at `on_lane_m` on `lane` to the end of the last of the lanes
    /// `continuation` lists (its first is `lane`, or inside a junction the next edge's lane;
    /// junction-internal lanes, which SUMO leaves out as
    /// "", are not counted: the end is read a few metres early). Stops counting beyond the look-ahead.
    static double continuation_end_m(const std::string& lane, double on_lane_m, const std::vector<std::string>& continuation,
                                     bool internal) {
        double end_m = api::Lane::getLength(lane) - on_lane_m;
        // Inside a junction `lane` is the internal lane, and the list starts on the next edge.
        for (std::size_t k = internal ? 0 : 1; k < continuation.size() && end_m <= kLeaderLookahead_m; ++k)
            if (!continuation[k].empty()) end_m += api::Lane::getLength(continuation[k]);
        return end_m;
    }

    /// Whether a person walks or stands on the vehicle's lane (when it is a shared lane,
    /// shared_lanes_) ahead of it within its stopping distance (vType decel) + kPersonApproach_m, on
    /// this edge or, beyond its end, on a shared lane of the next edge of its route. Persons are no vehicles, and getLeader
    /// does not give them: a break-it review's AVs drove at 13.9 m/s into persons walking on a road
    /// without a sidewalk (100 % AVs: 3 collisions, humans alone none). SUMO's own driver, which
    /// brakes for them, drives the AV meanwhile (hand_over). Inside a junction (`internal`) the
    /// next edge's shared lanes beyond the internal lane (a break-it review's bus AV accelerated at
    /// 1 m/s^2 across a junction toward persons walking on the lane beyond, then braked at its
    /// emergencyDecel, 7 m/s^2, once on it; humans did not).
    bool person_ahead(const std::string& id, Commanded& c, const std::string& lane, double on_lane_m, double v,
                      bool internal) const {
        if (lane.empty()) return false;  // on no lane (parked off the road at a stop)
        const double range_m = v * v / (2.0 * c.decel_mps2) + kPersonApproach_m;
        const double to_end_m = lane_length_m(lane) - on_lane_m;
        if (internal) {
            if (to_end_m >= range_m) return false;
            c.route = api::Vehicle::getRoute(id);  // rare (near a junction's end, persons about): as it is now
            const int index = api::Vehicle::getRouteIndex(id);  // the edge before the junction
            return index >= 0 && static_cast<std::size_t>(index) + 1 < c.route.size() &&
                   person_near_start(c.route[static_cast<std::size_t>(index) + 1], range_m - to_end_m);
        }
        std::string edge;
        if (shared_lanes_.count(lane)) {
            edge = api::Vehicle::getRoadID(id);
            for (const std::string& p : api::Edge::getLastStepPersonIDs(edge)) {
                if (api::Person::getLaneID(p) != lane) continue;
                const double ahead_m = api::Person::getLanePosition(p) - on_lane_m;
                if (ahead_m > -api::Vehicle::getLength(id) && ahead_m < range_m) return true;
            }
        }
        // The next edge's shared lanes whatever this lane is (the diff review: on a lane closed to
        // pedestrians leading onto a road without sidewalks, the AV looked only once in the
        // junction, and braked at 9 m/s^2 there; humans began at 4 m/s^2, 15 m earlier).
        if (to_end_m >= range_m) return false;
        if (edge.empty()) edge = api::Vehicle::getRoadID(id);
        const int index = api::Vehicle::getRouteIndex(id);
        if (!on_route_at(id, c, index, edge) || static_cast<std::size_t>(index) + 1 >= c.route.size()) return false;
        return person_near_start(c.route[static_cast<std::size_t>(index) + 1], range_m - to_end_m);
    }

    /// Whether a person is on a shared lane of `edge` within `within_m` [m] of its start.
    bool person_near_start(const std::string& edge, double within_m) const {
        for (const std::string& p : api::Edge::getLastStepPersonIDs(edge))
            if (shared_lanes_.count(api::Person::getLaneID(p)) && api::Person::getLanePosition(p) < within_m) return true;
        return false;
    }

    /// Whether `leader` drives against the vehicle's heading (by more than 90 degrees): a vehicle
    /// overtaking through the vehicle's lane towards it. A controller reads its speed as a leader's
    /// speed away from it (a break-it review: an AV drove head-on into an overtaking AV at 7 + 12
    /// m/s); SUMO's own driver, which treats it as oncoming, drives the vehicle meanwhile.
    static bool oncoming(const std::string& id, const std::string& leader) {
        const double apart_deg = std::fmod(std::abs(api::Vehicle::getAngle(id) - api::Vehicle::getAngle(leader)), 360.0);
        return apart_deg > 90.0 && apart_deg < 270.0;
    }

    /// The bumper-to-bumper gap [m] to `leader` when getLeader's distance is 0 or below (the vehicle
    /// is within its minGap of the leader): getLeader clamps the distance at 0 when the leader is
    /// on a lane beyond the vehicle's (a break-it review: an AV queued at a junction entry, its
    /// leader's front on the junction's internal lane, read a gap of its vType's minGap, 2.5 m,
    /// while its controller's 2 m standstill gap let it creep on into the leader: a collision at
    /// 0.43 m/s, the gap ending at -4.3 m). Measured along the vehicle's route to the leader's
    /// front, less the leader's length (getDrivingDistance); `fallback_m` when that has no value.
    double gap_inside_min_gap_m(const std::string& id, const std::string& leader, double fallback_m) const {
        const double to_front_m = api::Vehicle::getDrivingDistance(id, api::Vehicle::getRoadID(leader),
                                                                   api::Vehicle::getLanePosition(leader),
                                                                   api::Vehicle::getLaneIndex(leader));
        if (to_front_m == libsumo::INVALID_DOUBLE_VALUE || !std::isfinite(to_front_m)) return fallback_m;
        return to_front_m - api::Vehicle::getLength(leader);
    }

    /// The lateral position [m] of a vehicle's centre across its edge, from the edge's right side
    /// (lanes_across_, filled at load); NaN on a lane not in it.
    double lateral_m(const std::string& id, const std::string& lane) const {
        const auto it = lanes_across_.find(lane);
        return it == lanes_across_.end() ? std::numeric_limits<double>::quiet_NaN()
                                         : it->second.centre_m + api::Vehicle::getLateralLanePosition(id);
    }

    /// With SUMO's sublane model (sublane_) vehicles of one lane may drive side by side, and a vehicle
    /// may stand or drive across a lane line. getLeader looks along the vehicle's own lane: whether
    /// SUMO's leader is beside the vehicle rather than ahead of it (a gap below 0 with no lateral
    /// overlap: a break-it review's car passing an AV truck inside its lane read as its leader at
    /// -11.6 m, and the truck braked from 25 to 0 m/s in one tick; humans' min gaps in summary.csv
    /// read below 0 without a collision). Such a leader is no leader (read_road).
    bool beside(const std::string& id, const std::string& other) const {
        const std::string lane = api::Vehicle::getLaneID(id), other_lane = api::Vehicle::getLaneID(other);
        if (lane.empty() || other_lane.empty() || lane[0] == ':' || other_lane[0] == ':' ||
            api::Lane::getEdgeID(lane) != api::Lane::getEdgeID(other_lane))
            return false;
        return !(std::abs(lateral_m(other, other_lane) - lateral_m(id, lane)) <
                 (api::Vehicle::getWidth(id) + api::Vehicle::getWidth(other)) / 2.0);
    }

    /// With SUMO's sublane model a vehicle may drive across a lane line; ahead of an AV on the
    /// neighbouring lane, getLeader does not report it, though it is in the AV's way (a break-it
    /// review: an AV truck drove into a truck standing across the line at a lane drop, 2 collisions
    /// at 10 % AVs, humans alone none). The nearest neighbours' leader on the same edge whose width
    /// overlaps the AV's becomes the AV's leader when it is nearer than the one getLeader gave.
    /// Not every such vehicle: getNeighbors did not report one standing 1.5 m ahead halfway into
    /// the next lane (a QA exit road, 10 % AVs: an AV drove into it, 2 collisions); not solved. A
    /// scan of every vehicle on the AV's edge for lateral overlap instead (tried for another
    /// break-it review, whose AVs halfway into the next lane drove into the car ahead in the lane
    /// they were leaving) broke its motorway down: 30 % AVs, seeds 1-3, 436 / 211 / 284 vehicles
    /// through against 428 / 466 / 574 before (this rule with `beside`: 384 / 565 / 569).
    void straddling_leader(const std::string& id, std::size_t slot, RoadVehicle& r) const {
        const std::string lane = api::Vehicle::getLaneID(id);
        if (lane.empty() || lane[0] == ':') return;  // inside a junction: no common lateral frame
        const std::string edge = api::Lane::getEdgeID(lane);
        const double own_m = lateral_m(id, lane);
        const double own_half_m = api::Vehicle::getWidth(id) / 2.0;
        for (const int right : {0, kNeighborsRight})
            for (const auto& n : api::Vehicle::getNeighbors(id, kNeighborsLeaders | right)) {
                const auto it = slot_of_.find(n.first);
                const double gap_m = n.second + min_gap_m_[slot];  // bumper to bumper, as r.gap_m
                if (it == slot_of_.end() || !(gap_m > 0.0) || gap_m > kLeaderLookahead_m) continue;
                if (r.leader_slot >= 0 && !(gap_m < r.gap_m)) continue;
                const std::string other_lane = api::Vehicle::getLaneID(n.first);
                if (other_lane.empty() || api::Lane::getEdgeID(other_lane) != edge) continue;
                const double other_m = lateral_m(n.first, other_lane);
                if (!(std::abs(other_m - own_m) < own_half_m + api::Vehicle::getWidth(n.first) / 2.0)) continue;
                r.leader_slot = static_cast<long long>(it->second);
                r.gap_m = gap_m;
            }
        own_lane_change_leader(id, slot, lane, own_m, own_half_m, r);
    }

    /// The AV itself across a lane line, halfway through its lane change: the lane its body reaches
    /// into is looked along directly for a vehicle ahead that its width overlaps, which becomes the
    /// AV's leader when nearer (a break-it review: AVs whose reference lane had just become the next
    /// one drove into the car standing ahead in the lane they were leaving, which getNeighbors did
    /// not report). The review's motorway and lane drop (sublane, 30 % idm_sumo AVs, seeds 1-10 and
    /// 1-5): runs with an AV driving into a vehicle 3 -> 0; one run now has a human driving into
    /// an AV braking at 1.6 m/s (motorway seed 4); vehicles through 5094 -> 5234 and 2722 -> 2619,
    /// single seeds moving either way (motorway seed 2: 565 -> 332, seed 1: 384 -> 589).
    ///
    /// Both neighbouring lanes are also looked along for a vehicle (nearly) standing, below
    /// kStraddlerSpeed_mps, whose body reaches into the AV's own: getNeighbors missed such
    /// vehicles (an AV truck at 19 m/s drove into a car standing 0.6 m across the line 50 m after
    /// a ramp's end, and an AV car crept into another one: the lane drop at 30 % AVs, seeds 8 and
    /// 10, 11 and 196 collision records; now none on seeds 1-10, 4999 -> 5013 through). The price
    /// on the motorway (seeds 1-10, no collision before or after): 5253 -> 5102 through, seed 1
    /// 592 -> 430, the others within 20. Simple straddlers on a hand-written road were found by
    /// getLeader already, so no test here fails without this rule. Moving ones are left to
    /// getNeighbors: every overlapping vehicle broke the motorway down (seeds 1-5: 2646 -> 1795
    /// through, and one run with 187 collision records).
    void own_lane_change_leader(const std::string& id, std::size_t slot, const std::string& lane, double own_m,
                                double own_half_m, RoadVehicle& r) const {
        const auto here = lanes_across_.find(lane);
        if (here == lanes_across_.end()) return;
        const LaneAcross& l = here->second;
        const int side = own_m - own_half_m < l.centre_m - l.half_width_m   ? -1
                         : own_m + own_half_m > l.centre_m + l.half_width_m ? 1
                                                                            : 0;
        const double front_m = api::Vehicle::getLanePosition(id);
        for (const int other_side : {-1, 1}) {
            // On the side its body does not reach into, only a (nearly) standing vehicle.
            const bool slow_only = other_side != side;
            const std::string other_lane = l.edge + "_" + std::to_string(l.index + other_side);
            if (!lanes_across_.count(other_lane)) continue;  // no lane on that side
            for (const auto& other : api::Lane::getLastStepVehicleIDs(other_lane)) {
                const auto it = slot_of_.find(other);
                if (it == slot_of_.end() || it->second == slot) continue;
                // First, on that side: most vehicles move, and one call rules them out.
                if (slow_only && !(api::Vehicle::getSpeed(other) < kStraddlerSpeed_mps)) continue;
                const double gap_m = api::Vehicle::getLanePosition(other) - api::Vehicle::getLength(other) - front_m;
                if (!(gap_m >= 0.0) || gap_m > kLeaderLookahead_m || (r.leader_slot >= 0 && !(gap_m < r.gap_m))) continue;
                if (!(std::abs(lateral_m(other, other_lane) - own_m) < own_half_m + api::Vehicle::getWidth(other) / 2.0)) continue;
                r.leader_slot = static_cast<long long>(it->second);
                r.gap_m = gap_m;
            }
        }
    }

    /// RoadVehicle::merge_gap_m and merge_speed_mps: the nearest vehicle ahead on a neighbouring lane
    /// that must change into the AV's lane for its route and that SUMO holds back for the AV
    /// (getLaneChangeState: strategic, towards the AV's lane, blocked by the follower there), if it
    /// is nearer than the AV's own leader (so the AV is the follower it would come in front of),
    /// within kLetInRange_m, at least kLetInMinGap_m and kLetInMinTimeGap_s ahead (once letting it
    /// in: ahead at all). SUMO's
    /// lane-change model asks its drivers to fall back for such a vehicle; a car-following
    /// controller sees only its own lane, and its command overrode that request: in a QA weaving
    /// section at 30 % LSTM AVs a ramp driver ran 450 m beside the gap an AV 25-30 m behind it
    /// kept, stopped at the end of its lane and stood there 94 s while the section broke down
    /// (trips 87 -> 107 s). The loop bounds the AV's command by it (bridge/cosim.h). Once the AV
    /// lets a vehicle in, it goes on until that one is in or no longer wants to come: SUMO's
    /// blocked bits come and go as the gap opens.
    void let_in(const std::string& id, Commanded& c, RoadVehicle& r) const {
        // Once letting one in, the AV holds behind it down to SUMO's gap 0: releasing it at the
        // least gap let the AV pass a merger that had slowed to a standstill beside it.
        const double least_m =
            c.letting_in ? 0.0 : std::max(kLetInMinGap_m, kLetInMinTimeGap_s * r.state.speed_mps);
        double nearest_m = std::numeric_limits<double>::infinity();
        std::string merger;
        for (const int right : {0, kNeighborsRight}) {
            // The neighbour on the AV's left must go right, one on its right left.
            const int towards = right ? kLcaLeft : kLcaRight;
            const int blocked = right ? kLcaBlockedByLeftFollower : kLcaBlockedByRightFollower;
            for (const auto& n : api::Vehicle::getNeighbors(id, kNeighborsLeaders | right)) {
                // SUMO's gap, which ends the AV's minGap short of the neighbour: the room SUMO's lane
                // changer wants behind it (behind the bumper, a controller's 2 m standstill gap held
                // a merger that waited for the AV to the run's end).
                const double gap_m = n.second;
                // Nearer than the own leader, bumper to bumper (r.gap_m has the minGap back, read_road).
                const bool nearer = r.leader_slot < 0 || gap_m + min_gap_m_[r.slot] < r.gap_m;
                if (gap_m > kLetInRange_m || gap_m < least_m || !nearer || !(gap_m < nearest_m)) continue;
                // The state after SUMO's checks (second): the blocked bits are not in the model's wish (first).
                const int state = api::Vehicle::getLaneChangeState(n.first, right ? 1 : -1).second;
                if ((state & kLcaUnknown) || !(state & kLcaStrategic) || !(state & towards) ||
                    !((state & blocked) || c.letting_in))
                    continue;
                nearest_m = gap_m;
                merger = n.first;
            }
        }
        c.letting_in = !merger.empty();
        if (!c.letting_in) return;
        r.merge_gap_m = nearest_m;
        r.merge_speed_mps = api::Vehicle::getSpeed(merger);
        r.merge_secure_gap_m = api::Vehicle::getSecureGap(id, r.state.speed_mps, r.merge_speed_mps,
                                                          api::Vehicle::getDecel(merger), merger);
    }

    /// Whether the leader libsumo's getLeader gives a vehicle on `lane`, a leader on the
    /// junction-internal lane `leader_lane`, is a junction foe: not on the vehicle's own way through
    /// that junction (a crossing or merging vehicle, or one turning off from the same lane ahead).
    /// The way is the internal lanes between the consecutive lanes of `continuation` (getBestLanes'
    /// continuationLanes of the current lane, or inside a junction of the next edge's, which SUMO
    /// gives for 3 km ahead; the first is `lane` itself on a normal lane) and, inside a junction,
    /// those from `lane` on. A leader in a junction further ahead is on it as much as one in the
    /// next (a first version looked at the next junction only and dropped a freeway AV's leader
    /// 1.1 km ahead in the merge's end). getLeader reports such "link leaders" at a gap of 0 (it
    /// clamps SUMO's internal value, which measures to a conflict point), and a car-following
    /// controller brakes to a standstill for them in one tick: 27 AV ticks below -9 m/s^2 in a QA
    /// grid where SUMO's humans, which treat them as foes, had 1. Such a leader is left to SUMO's
    /// own driver (kJunctionFoeSpeedModeBits).
    bool junction_foe(const std::string& lane, bool internal, const std::vector<std::string>& continuation,
                      const std::string& leader_lane) const {
        if (internal && junction_links_.on_internal_path(lane, "", leader_lane)) return false;
        const std::string* from = internal ? nullptr : &lane;
        for (const std::string& next : continuation) {
            if (next.empty() || (from && next == *from)) continue;  // SUMO leaves internal lanes out as ""
            if (from && junction_links_.on_internal_path(*from, next, leader_lane)) return false;
            from = &next;
        }
        return true;
    }

    /// getBestLanes ends the continuation at the edge of the vehicle's next stop, so junction_foe
    /// finds no way beyond it (a break-it review: an AV with a stop on its edge took its leader in
    /// the junction after it for a foe; SUMO's driver took over, accelerated at 2.6 m/s^2 toward the
    /// stop 35 m ahead and then braked at 9 m/s^2 for 4 ticks). Whether `leader_lane` is on a path
    /// from the continuation's last normal lane (`lane` when it lists none) into a lane of the
    /// route's next edge. Called only for a vehicle with a stop ahead whose leader junction_foe
    /// calls a foe.
    bool on_way_past_stop_edge(const std::string& id, const std::string& lane, const std::vector<std::string>& continuation,
                               const std::string& leader_lane) const {
        std::string last = lane;
        for (const std::string& next : continuation)
            if (!next.empty()) last = next;
        if (last.empty() || last.front() == ':') return false;
        const std::string edge = api::Lane::getEdgeID(last);
        const std::vector<std::string> route = api::Vehicle::getRoute(id);
        for (std::size_t k = static_cast<std::size_t>(std::max(0, api::Vehicle::getRouteIndex(id))); k + 1 < route.size(); ++k) {
            if (route[k] != edge) continue;
            const int lanes = api::Edge::getLaneNumber(route[k + 1]);
            for (int i = 0; i < lanes; ++i)
                if (junction_links_.on_internal_path(last, route[k + 1] + "_" + std::to_string(i), leader_lane)) return true;
            return false;
        }
        return false;
    }

    /// Whether the AV is the first in line at the link `yield_m` [m] ahead (read_ahead): behind a
    /// vehicle that has yet to pass the link, the AV follows it. A leader no longer on the AV's edge
    /// has passed it, whatever getLeader's gap (measured to its rear along the AV's own way, it can
    /// be shorter than the way to the link: a break-it review's bus that had crossed an all-way stop
    /// was a leader 19 m ahead of an AV 22 m before the line, which then braked at 9 m/s^2 as one
    /// queued behind it; humans never did, 0 of 1,542 approaches against 9), where the link is at
    /// this lane's end (not a permissive light further on: the diff review).
    bool first_in_line(const RoadVehicle& r, double yield_m, const std::string& lane, double on_lane_m, bool internal,
                       const std::string& leader_lane) const {
        return r.leader_slot < 0 || !(r.gap_m < yield_m) ||
               (!leader_lane.empty() && !internal && !same_edge(leader_lane, lane) &&
                yield_m <= lane_length_m(lane) - on_lane_m + kScheduledStopTolerance_m);
    }

    /// Whether lanes `a` and `b` ("<edge>_<index>") are of the same edge, without building a string.
    static bool same_edge(const std::string& a, const std::string& b) {
        const std::size_t cut_a = a.rfind('_'), cut_b = b.rfind('_');
        return cut_a != std::string::npos && cut_a == cut_b && a.compare(0, cut_a, b, 0, cut_b) == 0;
    }

    /// Whether the link from `lane` to the route's next lane (continuation[1]) is one of the
    /// network's yield links (read_junction_links).
    bool must_yield(const std::string& lane, const std::vector<std::string>& continuation) const {
        if (continuation.size() < 2 || continuation[1].empty()) return false;
        const auto it = junction_links_.yield.find(lane);
        return it != junction_links_.yield.end() && std::find(it->second.begin(), it->second.end(), continuation[1]) != it->second.end();
    }

    /// An AV coming up behind a queue at a link where it must yield gets SUMO's safe speed
    /// (kQueuedYieldSpeedModeBits), which has no decel bound: coming at its controller's speed
    /// behind a car standing 18 m ahead, a break-it review's pi_saturation AV was cut from 13.89 to
    /// 12.18 m/s in one tick (-17 m/s^2; linear_acc -13) when the bits came on. So the bits come on
    /// only once that cap brakes no harder than the vType's decel in a tick; until then the AV
    /// brakes toward SUMO's follow speed behind its leader at that decel (queue_bound_mps,
    /// command_speed), or harder if its controller does. Returns the bits to set now.
    int queued_bits_now(const std::string& id, Commanded& c, const RoadVehicle& r, const std::string& leader_id) {
        const double v = r.state.speed_mps;
        const double sumo_gap_m = r.gap_m - min_gap_m_[r.slot];  // SUMO's gaps start at front + minGap
        const double follow_mps =
            api::Vehicle::getFollowSpeed(id, v, std::max(0.0, sumo_gap_m), api::Vehicle::getSpeed(leader_id),
                                         api::Vehicle::getDecel(leader_id), leader_id);
        if (!(v - follow_mps > c.decel_mps2 * dt_s_)) return kQueuedYieldSpeedModeBits;
        c.queue_bound_mps = follow_mps;
        return 0;
    }

    /// Near a link where the AV must yield (a minor road's junction, a stop sign, an all-way stop, a
    /// permissive green, a zipper merge; within its stopping distance at the vType's decel +
    /// kYieldApproach_m) and on through the junction (where the bits only grow), the AV's speedMode
    /// gains `near_bits`: kYieldSpeedModeBits (SUMO's
    /// safe speed and the vType's accel and decel) with no vehicle between it and the link,
    /// kQueuedYieldSpeedModeBits (the safe speed) behind one. SUMO then caps the controller's
    /// command by the speed at which its own driver would approach there, which holds the yielding
    /// and the stop-sign halts that speedMode 24 leaves out (without it every AV of a QA run crossed
    /// a minor road's junction at full speed into the cross traffic: 6 collisions where humans had
    /// none). That cap includes the vType's car following, so it is on only there. While the
    /// leader getLeader gives is a junction foe, near_bits holds kJunctionFoeSpeedModeBits too
    /// (junction_foe). The first in line and an AV with a junction foe (bits kYieldSpeedModeBits)
    /// are handed to SUMO's own driver (hand_over). Not with a speedMode of the user's
    /// (--av-speed-mode).
    void update_yielding(const std::string& id, Commanded& c, int near_bits, bool in_junction) {
        // Inside the junction the bits only grow: a hand-over is not ended there.
        const int bits = !switch_speed_mode_ ? 0 : near_bits | (in_junction ? c.yield_bits : 0);
        if (bits == c.yield_bits) return;
        api::Vehicle::setSpeedMode(id, speed_mode_ | bits | c.hand_over_bits);
        c.yield_bits = bits;
    }

    /// Whether an AV that must leave its lane soon (`leave_lane_soon`, read_ahead) goes to SUMO's
    /// own driver now (hand_over). Not while it is nearer its leader than its vType's minGap, where
    /// SUMO's driver, whose gaps start at minGap, brakes at its emergency decel (a break-it review:
    /// AVs queued on a short on-ramp behind a truck at 1.7 m/s and 2.3 m, minGap 2.5, got -9 m/s^2
    /// twice at the hand-over point, 14 warnings with pi_saturation where humans had none): until
    /// then its command comes down toward SUMO's follow speed there at the vType's decel
    /// (queue_bound_mps, command_speed), which opens the gap.
    bool lane_end_hand_over(const std::string& id, Commanded& c, const RoadVehicle& r, const std::string& leader_id,
                            bool leave_lane_soon) {
        if (!leave_lane_soon || !hand_over_lane_changes_) return false;
        if (c.sumo_drives || leader_id.empty() || !(r.gap_m < min_gap_m_[r.slot])) return true;
        const double follow_mps = api::Vehicle::getFollowSpeed(id, r.state.speed_mps, 0.0, api::Vehicle::getSpeed(leader_id),
                                                               api::Vehicle::getDecel(leader_id), leader_id);
        c.queue_bound_mps = std::isnan(c.queue_bound_mps) ? follow_mps : std::min(c.queue_bound_mps, follow_mps);
        return false;
    }

    /// Hands the vehicle to SUMO's own driver (`drives`: the bridge sends it no speed from this step
    /// on, setSpeed -1 at once and nothing in command_speed) or takes it back. Manoeuvres a
    /// car-following controller knows nothing of, on SUMO roads with the default speedMode
    /// (read_ahead):
    ///  - at a link where it must yield, the first in line (update_yielding's kYieldSpeedModeBits)
    ///    until it has left the junction: SUMO lets a vehicle go on the assumption that it
    ///    accelerates as its vType does. Under SUMO's cap alone the AVs of a QA priority cross
    ///    started from the line at their controller's 1 m/s^2 (SUMO's drivers: 2.6), SUMO stopped
    ///    them again when the gap closed, and their trips took 177 s against the humans' 63-102 s.
    ///    The AVs queued behind it keep their controllers. Likewise an AV whose leader is a junction
    ///    foe, while it is (kJunctionFoeSpeedModeBits), and once in a junction, until it has left it.
    ///  - within kLaneChangeApproach_m + its stopping distance (vType decel) of the end of a lane
    ///    it has to leave for its route, until it is on a lane its route goes on from, unless its
    ///    laneChangeMode leaves out the strategic changes (--av-lane-change-mode 0): SUMO's
    ///    lane-change model slows its drivers to find a gap in the lane they need. With the
    ///    controller's speed a QA road whose lane 0 closes to cars let 200 vehicles through in
    ///    500 s at 20 % AVs instead of the humans-only 241 (14 of 37 AVs stopped at the lane end).
    ///  - while it overtakes on an opposite-direction lane (on_opposite_lane).
    /// While SUMO's driver drives, it does so with its own checks (kYieldSpeedModeBits: safe speed,
    /// the vType's accel and decel, as SUMO's default speedMode 31): under the AV's speedMode
    /// without them it ignored the lower limits ahead (a break-it review: during a lane-end
    /// hand-over, right turns limited to 5.7-6.5 m/s taken at 13.9 m/s, up to 2.45 x the limit;
    /// humans at 6.3). Only where the engine switches the speedMode itself (the default).
    void hand_over(const std::string& id, Commanded& c, bool drives) {
        if (drives && !c.sumo_drives) api::Vehicle::setSpeed(id, -1.0);
        c.sumo_drives = drives;
        const int bits = drives && switch_speed_mode_ ? kYieldSpeedModeBits : 0;
        if (bits == c.hand_over_bits) return;
        c.hand_over_bits = bits;
        api::Vehicle::setSpeedMode(id, speed_mode_ | c.yield_bits | bits);
    }

    /// RoadVehicle::scheduled_stop_m: 0 while the vehicle stands at a stop (getStopState bit 0),
    /// a waypoint's speed as the limit ahead (waypoint_limit),
    /// the distance left to the target (at least 0) while its front is within the stop's range
    /// on the stop's edge, else the driving distance to the target, if SUMO can route there. Read
    /// only while a stop is ahead (Commanded::has_stops, from take_control on: the route's stops
    /// are known when the vehicle departs), so an AV without stops costs no libsumo call a tick.
    static void read_scheduled_stop(const std::string& id, Commanded& c, RoadVehicle& r) {
        // A waypoint (a stop with a speed > 0): no stop, a speed limit over [startPos, endPos]
        // (waypoint_limit); SUMO sets its stopped bit while the vehicle passes it. A break-it
        // review: AVs stopped there for good (a standing vehicle does not pass it), 0 of 20 arrived.
        // While the bit is set, the stop is the one read last (c.stop_speed_mps): no getStops then.
        if (api::Vehicle::getStopState(id) & 1) {
            if (c.stop_speed_mps > 0.0)
                waypoint_limit(c, r, 0.0, c.stop_speed_mps);
            else
                r.scheduled_stop_m = 0.0;
            return;
        }
        const auto stops = api::Vehicle::getStops(id, 1);
        if (stops.empty()) {
            c.has_stops = false;
            return;
        }
        const auto& next = stops.front();
        c.stop_speed_mps = next.speed;
        const bool waypoint = next.speed > 0.0;
        const double target_m = waypoint ? next.startPos : std::max(next.startPos, next.endPos - kScheduledStopTolerance_m);
        const std::string edge = api::Lane::getEdgeID(next.lane);
        if (api::Vehicle::getRoadID(id) == edge) {
            const double on_edge_m = api::Vehicle::getLanePosition(id);
            if (on_edge_m >= next.startPos && on_edge_m <= next.endPos) {
                if (waypoint)
                    waypoint_limit(c, r, 0.0, next.speed);
                else
                    r.scheduled_stop_m = std::max(0.0, target_m - on_edge_m);
                return;
            }
        }
        const double d_m = api::Vehicle::getDrivingDistance(id, edge, target_m);
        // INVALID_DOUBLE_VALUE (a large negative number): not on the route from here.
        if (!(d_m > libsumo::INVALID_DOUBLE_VALUE && d_m <= kLeaderLookahead_m)) return;
        if (waypoint)
            waypoint_limit(c, r, std::max(0.0, d_m), next.speed);
        else
            r.scheduled_stop_m = std::max(0.0, d_m);
    }

    /// A waypoint's speed [m/s] as the limit ahead (RoadVehicle::limit_gap_m, limit_speed_mps) when
    /// it binds before the lanes' limits: the lower v_lim^2 + 2 decel d, d [m] to where its range
    /// starts (0 within it).
    static void waypoint_limit(const Commanded& c, RoadVehicle& r, double d_m, double speed_mps) {
        const double envelope_mps2 = speed_mps * speed_mps + 2.0 * c.decel_mps2 * d_m;
        if (std::isfinite(r.limit_gap_m) &&
            !(envelope_mps2 < r.limit_speed_mps * r.limit_speed_mps + 2.0 * c.decel_mps2 * r.limit_gap_m))
            return;
        r.limit_gap_m = d_m;
        r.limit_speed_mps = speed_mps;
    }

    /// Gives a vehicle now in the network its slot; x0 = its odometer origin [m].
    void admit(const std::string& id, double x0_m) {
        const std::size_t slot = ids_.size();
        slot_of_.emplace(id, slot);
        ids_.push_back(id);
        x0_m_.push_back(x0_m);
        min_gap_m_.push_back(api::Vehicle::getMinGap(id));
        last_read_.emplace_back();
        commanded_.emplace_back();
        present_.push_back(slot);
        departures_.push_back(Departure{slot, id, api::Vehicle::getTypeID(id), api::Vehicle::getVehicleClass(id), api::Vehicle::getLength(id), time_s_,
                                        api::Vehicle::getEmergencyDecel(id)});
    }

    /// A vehicle that starts or ends a teleport (a user's time-to-teleport) jumps in speed and
    /// position: its last read is forgotten, so that accel_over_tick_mps2 takes SUMO's own
    /// acceleration (0) there. A break-it review's teleports read 28-250 m/s^2 in timeseries.csv and
    /// lifted those vehicles' energy indicator to 38-56 m^2/s^4 (others 0.2-2). Two calls a tick
    /// when no vehicle teleports.
    void note_teleports() {
        for (const bool starting : {true, false}) {
            if ((starting ? api::Simulation::getStartingTeleportNumber() : api::Simulation::getEndingTeleportNumber()) == 0) continue;
            for (const std::string& id : starting ? api::Simulation::getStartingTeleportIDList() : api::Simulation::getEndingTeleportIDList()) {
                const auto it = slot_of_.find(id);
                if (it != slot_of_.end()) last_read_[it->second] = LastRead{};
            }
        }
    }

    void note_departures() {
        if (!scenario_.on_sumo_road()) return;
        for (const std::string& id : api::Simulation::getDepartedIDList()) {
            const std::string first_edge = api::Vehicle::getRoute(id).front();
            const auto off = scenario_.sumo.edge_offset_m.find(first_edge);
            const double offset_m = off == scenario_.sumo.edge_offset_m.end() ? 0.0 : off->second;
            admit(id, offset_m + api::Vehicle::getLanePosition(id) - api::Vehicle::getDistance(id));
        }
    }

    void note_arrivals() {
        const std::vector<std::string> arrived = api::Simulation::getArrivedIDList();
        if (arrived.empty()) return;
        for (const std::string& id : arrived) {
            const auto it = slot_of_.find(id);
            if (it == slot_of_.end()) continue;
            arrivals_.push_back(it->second);
            present_.erase(std::remove(present_.begin(), present_.end(), it->second), present_.end());
        }
    }

    EngineOptions options_;
    ScenarioSpec scenario_;
    SumoFiles files_;
    bool loaded_ = false;
    bool holds_process_ = false;  ///< this engine holds g_simulation_in_use
    pid_t gui_pid_ = -1;  ///< the SUMO started for --gui, until it is reaped
    int speed_mode_ = 32, max_lanes_ = 1;
    bool switch_speed_mode_ = false;  ///< update_yielding may add bit 0 (SUMO roads, the default speedMode)
    bool hand_over_lane_changes_ = false;  ///< and SUMO's strategic lane changes are on (hand_over)
    bool cooperate_ = false;  ///< and the network has an edge of several lanes (let_in)
    /// The normal lanes that vehicles and pedestrians share (allowing pedestrians and more; not a
    /// sidewalk), read at load with the default speedMode (person_ahead).
    std::unordered_set<std::string> shared_lanes_;
    /// lane -> edge -> whether the lane has a link onto it (lane_leads_to)
    mutable std::unordered_map<std::string, std::unordered_map<std::string, bool>> leads_to_;
    /// lane -> next normal lane -> the internal lanes between them (internal_lanes_between)
    mutable std::unordered_map<std::string, std::unordered_map<std::string, std::vector<std::string>>> internal_between_;
    bool persons_walk_ = false;  ///< this tick: shared lanes and persons in the simulation (read_road)
    mutable std::unordered_map<std::string, double> lane_lengths_m_;  ///< lane_length_m's cache
    double yellow_min_decel_mps2_ = 3.0;  ///< SUMO's tls.yellow.min-decel (Commanded::yellow_decel_mps2) [m/s^2]
    bool sublane_ = false;    ///< SUMO's sublane model on a road of several lanes (straddling_leader)
    /// With sublane_: each normal lane across its edge (from the edge's right side), read at load.
    struct LaneAcross {
        double centre_m = 0.0, half_width_m = 0.0;
        std::string edge;
        int index = 0;
    };
    std::unordered_map<std::string, LaneAcross> lanes_across_;
    JunctionLinks junction_links_;  ///< read_junction_links of the network (SUMO roads, the default speedMode)
    double t0_s_ = 0.0, dt_s_ = 0.0, time_s_ = 0.0;
    std::string version_;
    std::vector<std::string> ids_, road_files_;   // by slot
    std::vector<double> x0_m_, min_gap_m_;        // by slot
    /// What read_road read of a vehicle at its last tick (accel_over_tick_mps2, the opposite lane).
    struct LastRead {
        double t_s = -std::numeric_limits<double>::infinity();  ///< when [s] (-inf: never)
        double speed_mps = 0.0;
        double position_m = std::numeric_limits<double>::quiet_NaN();  ///< as reported (RoadVehicle)
    };
    std::vector<LastRead> last_read_;  // by slot
    std::vector<Commanded> commanded_;            // by slot
    std::vector<std::size_t> present_;            // slots in the network, ascending
    std::vector<Departure> departures_;
    std::vector<std::size_t> arrivals_, collided_;
    std::map<std::string, std::string> av_type_of_;  // a vType -> the AVs' copy of it (av_type_of)
    std::set<std::string> av_copies_;                // those copies' names
    DeclaredVTypes declared_vtypes_;  // the user's own vType ids starting "av_" and car-following models (declared_vtypes)
    std::string default_car_follow_model_;  // SUMO's carfollow.model option: the model of a vType that names none
    std::unordered_map<std::string, std::size_t> slot_of_;
};

}  // namespace l2d
