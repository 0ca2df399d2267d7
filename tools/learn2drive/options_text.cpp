#include "tools/learn2drive/options_text.h"

#include <cmath>

#include "common/error.h"
#include "common/format.h"

#include <vector>

namespace l2d::cli {

std::map<std::string, std::string> options_as_text(const boost::program_options::variables_map& vm) {
    std::map<std::string, std::string> out;
    for (const auto& [name, value] : vm) {
        const boost::any& v = value.value();
        std::string text;
        if (const auto* s = boost::any_cast<std::string>(&v)) text = *s;
        else if (const auto* i = boost::any_cast<int>(&v)) text = std::to_string(*i);
        else if (const auto* u = boost::any_cast<unsigned long long>(&v)) text = std::to_string(*u);
        else if (const auto* b = boost::any_cast<bool>(&v)) text = *b ? "true" : "false";
        else if (const auto* d = boost::any_cast<double>(&v)) text = format_number(*d);
        else if (const auto* list = boost::any_cast<std::vector<std::string>>(&v)) {
            for (std::size_t k = 0; k < list->size(); ++k) text += (k ? "," : "") + (*list)[k];
        } else if (v.empty()) {
            text = "true";  // a switch without a value (e.g. --help)
        }
        out[name] = text;
    }
    return out;
}

void check_at_most(double value, double limit, const std::string& option, const std::string& unit) {
    // Whole numbers in full ("100000 vehicles", not the shortest round trip "1e+05").
    const auto text = [](double x) {
        return std::abs(x) < 1e15 && x == std::floor(x) ? format_fixed(x, 0) : format_number(x);
    };
    if (value > limit)
        throw InputError(option + ": " + text(value) + " " + unit + " is above the limit of " + text(limit) + " " + unit);
}

}  // namespace l2d::cli
