// libsumo (in-process) build of the SUMO engine; see sumo_engine.h.
#include "bridge/sumo_engine.h"

#include <libsumo/libsumo.h>

namespace api = libsumo;
#define L2D_SUMO_ENGINE_CLASS LibsumoEngine
#include "bridge/sumo_engine_impl.inc"

namespace l2d {

std::unique_ptr<Engine> make_sumo_engine(const EngineOptions& options) {
    if (options.gui) return make_sumo_gui_engine(options);
    return std::make_unique<LibsumoEngine>(options);
}

namespace {
const EngineRegistrar registrar("sumo", make_sumo_engine);
}

}  // namespace l2d
