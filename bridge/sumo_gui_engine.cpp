// libtraci build of the SUMO engine, for --gui (sumo-gui as a separate process); see sumo_engine.h.
#include "bridge/sumo_engine.h"

#include <libsumo/libtraci.h>

namespace api = libtraci;
#define L2D_SUMO_ENGINE_CLASS LibtraciEngine
#include "bridge/sumo_engine_impl.inc"

namespace l2d {

std::unique_ptr<Engine> make_sumo_gui_engine(const EngineOptions& options) {
    return std::make_unique<LibtraciEngine>(options);
}

}  // namespace l2d
