#include "bridge/engine.h"


namespace l2d {

EngineRegistry& EngineRegistry::instance() {
    static EngineRegistry registry;
    return registry;
}

}  // namespace l2d
