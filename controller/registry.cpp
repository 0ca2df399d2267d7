#include "controller/registry.h"

#include <algorithm>
#include <sstream>

namespace l2d {

ControllerRegistry& ControllerRegistry::instance() {
    static ControllerRegistry registry;
    return registry;
}

void ControllerRegistry::add(const std::string& name, const std::string& summary,
                             ControllerFactory factory) {
    entries_[name] = Entry{summary, std::move(factory)};
}

std::unique_ptr<CarFollowingController> ControllerRegistry::create(
    const std::string& name, const ControllerConfig& config) const {
    auto it = entries_.find(name);
    if (it == entries_.end()) {
        std::ostringstream msg;
        msg << "unknown controller '" << name << "' (known:";
        for (const auto& [known, entry] : entries_) msg << ' ' << known;
        msg << ')';
        throw ControllerError(msg.str());
    }
    return it->second.factory(config);
}

bool ControllerRegistry::contains(const std::string& name) const {
    return entries_.count(name) != 0;
}

std::vector<std::string> ControllerRegistry::names() const {
    std::vector<std::string> out;
    for (const auto& [name, entry] : entries_) out.push_back(name);
    return out;
}

std::string ControllerRegistry::summary(const std::string& name) const {
    auto it = entries_.find(name);
    return it == entries_.end() ? std::string() : it->second.summary;
}

ParamReader::ParamReader(const ControllerConfig& config, std::string controller_name)
    : params_(config.params), controller_name_(std::move(controller_name)) {}

double ParamReader::get(const std::string& key, double default_value) {
    known_.push_back(key);
    auto it = params_.find(key);
    return it == params_.end() ? default_value : it->second;
}

void ParamReader::reject_unknown() const {
    for (const auto& [key, value] : params_) {
        if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
        std::ostringstream msg;
        msg << "controller '" << controller_name_ << "': unknown parameter '" << key << "' (known:";
        for (const auto& known : known_) msg << ' ' << known;
        msg << ')';
        throw ControllerError(msg.str());
    }
}

}  // namespace l2d
