// Car-following controller interface shared by the AV controllers, the human-driver models,
// training tools, tests and both engines.
//
// Reads, once per engine tick of length dt_s:
//   gap_m            bumper-to-bumper gap to the leader [m] (may be measured with noise)
//   speed_mps        own speed [m/s]
//   leader_speed_mps leader speed [m/s]
// Returns the commanded acceleration [m/s^2] for the coming tick. A controller may keep state
// between calls (e.g. a running speed average or an LSTM hidden state); reset() returns it to
// the state it had right after construction.
#pragma once

#include <memory>
#include <string>

namespace l2d {

/// The gap [m] an AV observes when no vehicle is within the engine's look-ahead: a free road, the
/// leader taken at the AV's own speed (bridge/engine.h kLeaderLookahead_m is this value). A
/// controller may treat a gap of 99 % of it or more (sensor noise) as no leader at all.
inline constexpr double kFreeRoadGap_m = 1000.0;

struct Observation {
    double gap_m = 0.0;             ///< bumper-to-bumper gap to the leader [m]
    double speed_mps = 0.0;         ///< own speed [m/s]
    double leader_speed_mps = 0.0;  ///< leader speed [m/s]
};

class CarFollowingController {
public:
    virtual ~CarFollowingController() = default;
    /// Acceleration [m/s^2] to apply over the next tick of length dt_s [s]. Checks its input first
    /// and throws ControllerError when an observation is not finite or a speed is beyond
    /// +-kMaxObservedSpeed_mps (controller/checks.h require_valid_observation), or dt_s is outside
    /// [kMinStepLength_s, kMaxStepLength_s] = [0.001, 10] s: a library caller's NaN gap came back
    /// as a NaN acceleration, dt = -1 was taken, and FollowerStopper's window at dt = 1e-9 s threw
    /// std::bad_alloc (a break-it review of the installed package). Then step_mps2.
    double acceleration_mps2(const Observation& obs, double dt_s);
    /// Forget all internal state.
    virtual void reset() {}
    /// The vehicle ahead is now a different one (a cut-in, a lane change, the leader leaving the
    /// road) or appeared or vanished; called before the next acceleration_mps2(). Each controller
    /// documents its policy (default: carry all state over).
    virtual void leader_changed() {}
    /// Throws ControllerError if the controller cannot run at engine ticks of dt_s [s]; the
    /// bridge calls it once before a run (default: any dt in acceleration_mps2's range works).
    virtual void check_step(double /*dt_s*/) const {}
    /// Registry name of this controller ("idm", "follower_stopper", ...).
    virtual std::string name() const = 0;

protected:
    /// The controller's law, on an observation and dt_s acceleration_mps2 has checked.
    virtual double step_mps2(const Observation& obs, double dt_s) = 0;
};

}  // namespace l2d
