#include "bridge/sumocfg.h"

#include "bridge/engine.h"  // kMaxSeed

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace l2d {
namespace fs = std::filesystem;
namespace {

constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;

std::string xml_escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

/// The value of <name value="..."/>, if the element is there.
std::optional<std::string> option_value(const std::string& text, const std::string& name) {
    const std::regex re("<" + name + "\\s+value\\s*=\\s*\"([^\"]*)\"");
    std::smatch m;
    if (!std::regex_search(text, m, re)) return std::nullopt;
    return m[1].str();
}

std::vector<std::string> split_list(const std::string& value) {
    std::vector<std::string> out;
    std::string item;
    for (char c : value) {
        if (c == ',' || c == ' ' || c == '\t') {
            if (!item.empty()) out.push_back(item);
            item.clear();
        } else {
            item += c;
        }
    }
    if (!item.empty()) out.push_back(item);
    return out;
}

}  // namespace

SumoConfig read_sumocfg(const std::string& path) {
    const std::string where = "--sumocfg " + path + ": ";
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw InputError(where + "cannot open: " + std::strerror(errno));
    if (!S_ISREG(st.st_mode)) throw InputError(where + "not a regular file");
    if (static_cast<std::uintmax_t>(st.st_size) > kMaxConfigBytes) throw InputError(where + "larger than 16 MiB");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(where + "cannot open: " + std::strerror(errno));
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string text = buffer.str();
    if (text.find("<configuration") == std::string::npos)
        throw InputError(where + "not a SUMO configuration (no <configuration> element)");
    SumoConfig cfg;
    cfg.path = path;
    const fs::path dir = fs::absolute(fs::path(path)).parent_path();
    const auto resolve = [&](const std::string& name) {
        const fs::path p(name);
        return (p.is_absolute() ? p : dir / p).lexically_normal().string();
    };
    const auto check_file = [&](const std::string& option, const std::string& file) {
        struct stat fst {};
        if (::stat(file.c_str(), &fst) != 0)
            throw InputError(where + option + " " + file + ": " + std::strerror(errno));
        if (!S_ISREG(fst.st_mode)) throw InputError(where + option + " " + file + ": not a regular file");
    };
    const auto net = option_value(text, "net-file");
    if (!net || net->empty()) throw InputError(where + "names no net-file");
    cfg.net_file = resolve(*net);
    check_file("net-file", cfg.net_file);
    if (const auto r = option_value(text, "route-files"))
        for (const auto& f : split_list(*r)) {
            cfg.route_files.push_back(resolve(f));
            check_file("route-files", cfg.route_files.back());
        }
    if (const auto a = option_value(text, "additional-files"))
        for (const auto& f : split_list(*a)) {
            cfg.additional_files.push_back(resolve(f));
            check_file("additional-files", cfg.additional_files.back());
        }
    const auto number = [&](const std::string& name) -> std::optional<double> {
        const auto v = option_value(text, name);
        if (!v) return std::nullopt;
        const auto x = parse_finite(*v);
        if (!x) throw InputError(where + name + " '" + *v + "' is not a number of seconds");
        return x;
    };
    cfg.begin_s = number("begin");
    cfg.end_s = number("end");
    cfg.step_length_s = number("step-length");
    if (const auto v = option_value(text, "seed")) {
        const auto seed = parse_integer(*v);
        if (!seed || *seed < 0 || static_cast<unsigned long long>(*seed) > kMaxSeed)
            throw InputError(where + "seed '" + *v + "' is not an integer in [0, " + std::to_string(kMaxSeed) + "]");
        cfg.seed = static_cast<unsigned long long>(*seed);
    }
    return cfg;
}

void write_sumocfg(const std::string& path, const std::string& net_file, const std::vector<std::string>& route_files,
                   const std::vector<std::string>& additional_files, double begin_s, double end_s, double step_length_s,
                   const std::vector<std::pair<std::string, std::string>>& extra) {
    const auto join = [](const std::vector<std::string>& v) {
        std::string s;
        for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
        return s;
    };
    std::ostringstream out;
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- written by learn2drive run (save-sumocfg option) -->\n"
        << "<configuration>\n    <input>\n        <net-file value=\"" << xml_escape(net_file) << "\"/>\n";
    if (!route_files.empty()) out << "        <route-files value=\"" << xml_escape(join(route_files)) << "\"/>\n";
    if (!additional_files.empty())
        out << "        <additional-files value=\"" << xml_escape(join(additional_files)) << "\"/>\n";
    out << "    </input>\n    <time>\n        <begin value=\"" << format_significant(begin_s, 12) << "\"/>\n";
    if (end_s > begin_s) out << "        <end value=\"" << format_significant(end_s, 12) << "\"/>\n";
    out << "        <step-length value=\"" << format_significant(step_length_s, 12) << "\"/>\n    </time>\n";
    if (!extra.empty()) {
        out << "    <processing>\n";
        for (const auto& [name, value] : extra)
            out << "        <" << name << " value=\"" << xml_escape(value) << "\"/>\n";
        out << "    </processing>\n";
    }
    out << "</configuration>\n";
    write_file_atomically(path, out.str());
}

}  // namespace l2d
