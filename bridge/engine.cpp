#include "bridge/engine.h"

#include "bridge/errors.h"

#include <sstream>

namespace l2d {

EngineRegistry& EngineRegistry::instance() {
    static EngineRegistry registry;
    return registry;
}

void EngineRegistry::add(const std::string& name, EngineFactory factory) { entries_[name] = std::move(factory); }

std::unique_ptr<Engine> EngineRegistry::create(const std::string& name, const EngineOptions& options) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) {
        std::ostringstream msg;
        msg << "--engine: unknown engine '" << name << "' (known:";
        for (const auto& [known, f] : entries_) msg << ' ' << known;
        msg << ')';
        throw InputError(msg.str());
    }
    return it->second(options);
}

std::vector<std::string> EngineRegistry::names() const {
    std::vector<std::string> out;
    for (const auto& [name, f] : entries_) out.push_back(name);
    return out;
}

}  // namespace l2d
