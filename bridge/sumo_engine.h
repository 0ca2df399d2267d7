// SumoEngine: SUMO through libsumo, in-process and headless (the default engine). Humans are
// SUMO's own IDM (one vType per parameter set, speedDev 0); the lead and the AVs run with
// speedMode 32 (every SUMO check off) and take the speed set by command_speed exactly on the
// next step. dt_s() is Simulation::getDeltaT(): 0.033 s for a requested 1/30 s.
// SUMO runs with --collision.action warn, --collision.mingap-factor 0 (a collision is a real
// overlap) and --time-to-teleport -1, so collisions are reported, never hidden by teleports.
// One SUMO simulation per process (a libsumo limit); load() may be called again after close().
//
// SumoGuiEngine ("sumo-gui" engine, --gui): the same over libtraci with sumo-gui for watching.
#pragma once

#include "bridge/engine.h"

#include <memory>

namespace l2d {

std::unique_ptr<Engine> make_sumo_engine(const EngineOptions& options);
std::unique_ptr<Engine> make_sumo_gui_engine(const EngineOptions& options);

}  // namespace l2d
