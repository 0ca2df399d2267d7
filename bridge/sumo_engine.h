// SumoEngine: SUMO through libsumo, in-process and headless (the default engine). Humans are
// SUMO's own IDM (one vType per parameter set, speedDev 0); the lead and the AVs run with
// speedMode 32 (every SUMO check off) and take the speed set by command_speed exactly on the
// next step. dt_s() is Simulation::getDeltaT(): 0.033 s for a requested 1/30 s.
// SUMO runs with --collision.action warn, --collision.mingap-factor 0 (a collision is a real
// overlap) and --time-to-teleport -1, so collisions are reported, never hidden by teleports.
// One SUMO simulation per process (a libsumo limit); load() may be called again after close().
// read_road gives each vehicle's position [m] as its odometer (getDistance) from its entry
// point, continued by v dt while it overtakes on an opposite-direction lane (where SUMO counts
// along that lane; it has no leader there), and its acceleration [m/s^2] as the speed change over
// the last tick / dt (SUMO's getAcceleration on its first tick and at a teleport's start and end),
// which holds SUMO's emergency stops.
//
// On SUMO roads (--sumocfg, freeway, ring2) the AVs get speedMode 24 (or the user's
// --av-speed-mode) instead, and the engine reads, for each commanded vehicle, the road ahead
// (RoadVehicle: red or yellow lights, the end of a lane it must leave, lower limits, its scheduled
// stops). With the default speedMode it also leaves two manoeuvres a car-following controller
// knows nothing of to SUMO's own driver (no speed sent): at a link where it must yield (minor
// road, stop sign, all-way stop, permissive green, zipper) the first in line, through the
// junction (the AVs queued behind it keep their controllers under SUMO's safe speed), and before
// the end of a lane it must leave for its route, until it has changed lanes. A leader that libsumo reports inside a junction off the AV's own way (a junction
// foe) is no leader in RoadVehicle; SUMO's own driver drives the AV while it is there, and a
// hand-over is not ended inside a junction (sumo_engine_impl.inc: read_ahead, junction_foe,
// update_yielding, hand_over).
//
// SumoGuiEngine (the "sumo" engine with EngineOptions::gui, `run --gui`): the same over libtraci
// with sumo-gui for watching.
#pragma once

#include "engine.h"

#include <memory>

namespace l2d {

std::unique_ptr<Engine> make_sumo_engine(const EngineOptions& options);
std::unique_ptr<Engine> make_sumo_gui_engine(const EngineOptions& options);

}  // namespace l2d
