#include "tools/learn2drive/controller_params.h"

#include "common/error.h"
#include "common/format.h"
#include "controller/registry.h"

#include <algorithm>
#include <optional>

namespace l2d::cli {

std::map<std::string, double> parse_controller_params(const std::vector<std::string>& items, const std::string& controller) {
    std::map<std::string, double> out;
    for (const auto& item : items) {
        const auto eq = item.find('=');
        if (eq == std::string::npos || eq == 0)
            throw InputError("--controller-param: expected NAME=VALUE, got '" + item + "'");
        std::string name = item.substr(0, eq);
        const std::optional<double> x = parse_finite(item.substr(eq + 1));
        if (!x) throw InputError("--controller-param: '" + item + "' has no finite numeric value");
        if (const auto dot = name.find('.'); dot != std::string::npos) {
            const std::string scope = name.substr(0, dot);
            name = name.substr(dot + 1);
            const std::vector<ControllerParam>* scoped = nullptr;
            try {
                scoped = &ControllerRegistry::instance().at(scope).factory.params;
            } catch (const ControllerError& e) {  // "unknown controller 'x' (known: ...)"
                throw InputError("--controller-param: '" + item + "': " + e.what());
            }
            // Checked whichever controller runs (see the header).
            const auto& params = *scoped;
            if (std::none_of(params.begin(), params.end(), [&](const ControllerParam& p) { return p.name == name; })) {
                std::string known;
                for (const auto& p : params) known += " " + p.name;
                throw InputError("--controller-param: '" + item + "': controller '" + scope + "' has no parameter '" + name +
                                 "' (known:" + known + ")");
            }
            if (scope != controller) continue;
        }
        if (!out.emplace(name, *x).second) throw InputError("--controller-param: '" + name + "' is given twice");
    }
    return out;
}


bool controller_param_applies(const std::string& item, const std::string& controller) {
    try {
        return !parse_controller_params({item}, controller).empty();
    } catch (const InputError&) {
        return true;
    }
}

}  // namespace l2d::cli
