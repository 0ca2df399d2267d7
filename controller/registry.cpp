#include "controller/registry.h"

#include "common/format.h"

#include <algorithm>
#include <sstream>

namespace l2d {

ControllerRegistry& ControllerRegistry::instance() {
    static ControllerRegistry registry;
    return registry;
}

ParamReader::ParamReader(const ControllerConfig& config, std::string controller_name)
    : params_(config.params), controller_name_(std::move(controller_name)) {}

double ParamReader::get(const std::string& key, double default_value) {
    known_.push_back(key);
    auto it = params_.find(key);
    return it == params_.end() ? default_value : it->second;
}

std::unique_ptr<CarFollowingController> ControllerRegistry::create(const std::string& name,
                                                                   const ControllerConfig& config) const {
    if (!config.model_path.empty() && !reads_model_file(name)) throw ControllerError(no_model_file_message(name));
    return Registry::create(name, config);
}

std::string ControllerRegistry::names_with(bool ControllerFactory::*flag) const {
    std::string names;
    for (const auto& [name, entry] : entries())
        if (entry.factory.*flag) names += (names.empty() ? "" : ", ") + name;
    return names;
}

std::string ControllerRegistry::no_model_file_message(const std::string& name) const {
    const std::string readers = names_with(&ControllerFactory::reads_model_file);
    return "controller '" + name + "' reads no model file (" + (readers.empty() ? "none does" : "only " + readers + " reads one") + ")";
}

std::string ControllerRegistry::describe() const {
    // The ranges bound magnitudes (ParamTable); signs and orderings are each controller's own
    // check, so an edge such as a_min_mps2 = 0 may still be refused.
    std::string out = "NAME = DEFAULT  [plausible range; the controller also checks signs, e.g. a_min_mps2 < 0]  meaning\n";
    for (const auto& [name, entry] : entries()) {
        out += name + "  " + entry.summary + "\n";
        if (entry.factory.params.empty()) out += "    (no --controller-param parameters)\n";
        for (const ControllerParam& p : entry.factory.params)
            out += "    " + p.name + " = " + format_number(p.default_value) + "  [" + format_number(p.lo) +
                   ", " + format_number(p.hi) + "]  " + p.description + "\n";
    }
    return out;
}

void check_plausible_range(double value, double lo, double hi, const std::string& name,
                           const std::string& context) {
    if (value >= lo && value <= hi) return;
    throw ControllerError(context + name + " = " + format_number(value) +
                          " is outside the plausible range [" + format_significant(lo, 6) + ", " +
                          format_significant(hi, 6) + "]");
}

void ParamReader::reject_unknown() const {
    for (const auto& [key, value] : params_) {
        if (std::find(known_.begin(), known_.end(), key) != known_.end()) continue;
        std::ostringstream msg;
        msg << "controller '" << controller_name_ << "': unknown parameter '" << key << "' (";
        if (known_.empty()) msg << "it takes no parameters";  // "(known:)" said nothing (a break-it review)
        else msg << "known:";
        for (const auto& known : known_) msg << ' ' << known;
        msg << ')';
        throw ControllerError(msg.str());
    }
}

}  // namespace l2d
