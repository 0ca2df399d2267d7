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


}  // namespace l2d::cli
