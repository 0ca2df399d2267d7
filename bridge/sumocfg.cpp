#include "bridge/sumocfg.h"

#include "bridge/engine.h"  // kMaxSeed
#include "bridge/sumo_file.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "common/input_file.h"

#include <boost/property_tree/ptree.hpp>
#include <boost/property_tree/xml_parser.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

namespace l2d {
namespace fs = std::filesystem;
namespace pt = boost::property_tree;
namespace {

constexpr std::uintmax_t kMaxConfigBytes = 16u << 20;
/// Includes followed below a route or additional file (a file including itself stops there).
constexpr int kMaxIncludeDepth = 8;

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

/// Option elements of a SUMO configuration: name -> value of every element with a `value`
/// attribute below the root, at any depth (SUMO reads sections by their options alone), synonyms
/// under their long names; a later element replaces an earlier one.
using Options = std::map<std::string, std::string>;

const std::map<std::string, std::string>& synonyms() {
    static const std::map<std::string, std::string> table{{"n", "net-file"},     {"net", "net-file"},
                                                          {"r", "route-files"},  {"routes", "route-files"},
                                                          {"a", "additional-files"}, {"additional", "additional-files"},
                                                          {"b", "begin"},        {"e", "end"}};
    return table;
}

void collect_options(const pt::ptree& node, Options& out) {
    for (const auto& [name, child] : node) {
        if (name == "<xmlattr>" || name == "<xmlcomment>") continue;
        if (const auto value = child.get_optional<std::string>("<xmlattr>.value")) {
            const auto syn = synonyms().find(name);
            out[syn == synonyms().end() ? name : syn->second] = *value;
        }
        collect_options(child, out);
    }
}

}  // namespace

std::vector<std::string> split_sumo_list(const std::string& value) {
    std::vector<std::string> out;
    std::stringstream in(value);
    for (std::string item; std::getline(in, item, ',');) {
        const auto first = item.find_first_not_of(" \t\r\n");
        if (first == std::string::npos) continue;
        out.push_back(item.substr(first, item.find_last_not_of(" \t\r\n") - first + 1));
    }
    return out;
}

namespace {

/// Seconds from SUMO's time forms: "12.5", "h:m:s" or "d:h:m:s" (each part a number).
std::optional<double> parse_time_s(const std::string& text) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ':');) parts.push_back(part);
    if (!text.empty() && text.back() == ':') return std::nullopt;
    if (parts.size() == 1) return parse_finite(text);
    if (parts.size() != 3 && parts.size() != 4) return std::nullopt;
    static constexpr double kUnit_s[] = {86400.0, 3600.0, 60.0, 1.0};
    double total_s = 0.0;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const auto x = parse_finite(parts[i]);
        if (!x) return std::nullopt;
        total_s += *x * kUnit_s[4 - parts.size() + i];
    }
    return total_s;
}

bool is_true(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text == "true" || text == "1" || text == "yes" || text == "on" || text == "x" || text == "t";
}

Options read_options(const std::string& path, const std::string& where) {
    std::istringstream text;
    try {
        text.str(read_regular_file(path, kMaxConfigBytes, "SUMO configuration"));
    } catch (const InputError& e) {
        throw InputError(std::string("--sumocfg ") + e.what());
    }
    pt::ptree tree;
    try {
        pt::read_xml(text, tree, pt::xml_parser::no_comments);
    } catch (const pt::xml_parser_error& e) {
        throw InputError(where + "not a SUMO configuration: not well-formed XML (line " + std::to_string(e.line()) + ": " + e.message() + ")");
    }
    // One root element; SUMO does not read its name (<configuration>, older <sumoConfiguration>).
    const auto root = std::find_if(tree.begin(), tree.end(), [](const auto& child) { return child.first != "<xmlcomment>"; });
    if (root == tree.end()) throw InputError(where + "not a SUMO configuration (no root element)");
    Options options;
    collect_options(root->second, options);
    return options;
}

// The options of refused_sumo_option. Found by break-it reviews: the files of the save- options
// and the help were written beside the sumocfg (one naming the run's staging folder) or into the
// working folder, and the run then failed ("The option carfollow.model is unknown") blaming the
// user's scenario; mesosim ran with every AV at position 0 and lane -1073741824.
using Set = RefusedSumoOption::Set;
constexpr RefusedSumoOption kRefusedSumoOptions[] = {
    {"save-configuration", "C", Set::when_named,
     "SUMO would write its configuration and run nothing (learn2drive run --save-sumocfg saves the run's)"},
    {"save-template", "", Set::when_named, "SUMO would write a configuration template and run nothing (run sumo --save-template FILE yourself)"},
    {"save-schema", "", Set::when_named, "SUMO would write the configuration schema and run nothing (run sumo --save-schema FILE yourself)"},
    {"help", "?", Set::when_true, "SUMO would print its help and run nothing (run sumo --help)"},
    {"version", "V", Set::when_true, "SUMO would print its version and run nothing (a run's manifest.json names it: engine_version)"},
    {"print-options", "", Set::when_true, "SUMO would print every option's value on the run's terminal (run sumo --print-options yourself)"},
    {"load-state", "", Set::when_named,
     "the vehicles a saved state brings are not tracked by the bridge (no AV would see them, no output would have "
     "them); start from the routes"},
    {"mesosim", "", Set::when_true, "the bridge drives vehicles on lanes, which SUMO's mesoscopic model does not have (run it without mesosim)"},
    {"remote-port", "", Set::when_not_zero,
     "SUMO would wait for a TraCI client on that port before its first step; the run is SUMO's client itself "
     "(run sumo -c with it to drive it from your own client)"}};

/// The sumocfg options a run cannot take: exit 2 naming them (read_sumocfg).
template <class Option>
void refuse_options_the_run_cannot_take(const Option& option, const std::string& where) {
    for (const auto& refused : kRefusedSumoOptions)
        if (const auto v = option(refused.name); v && (refused.set == Set::when_true    ? is_true(*v)
                                                       : refused.set == Set::when_named ? !split_sumo_list(*v).empty()
                                                                                        : trimmed(*v) != "0" && !trimmed(*v).empty()))
            throw InputError(where + refused.name + " is set: " + refused.reason);
}

}  // namespace

const RefusedSumoOption* refused_sumo_option(const std::string& name) {
    for (const auto& refused : kRefusedSumoOptions)
        if (name == refused.name || (*refused.synonym != '\0' && name == refused.synonym)) return &refused;
    return nullptr;
}

SumoConfig read_sumocfg(const std::string& path) {
    const std::string where = "--sumocfg " + path + ": ";
    const Options options = read_options(path, where);
    const auto option = [&](const std::string& name) -> std::optional<std::string> {
        const auto it = options.find(name);
        return it == options.end() ? std::nullopt : std::optional<std::string>(it->second);
    };
    refuse_options_the_run_cannot_take(option, where);
    SumoConfig cfg;
    cfg.path = path;
    const fs::path dir = fs::absolute(fs::path(path)).parent_path();
    const auto resolve = [&](const std::string& name) {
        const fs::path p(name);
        return (p.is_absolute() ? p : dir / p).lexically_normal().string();
    };
    const auto check_file = [&](const std::string& name, const std::string& file) {
        struct stat fst {};
        if (::stat(file.c_str(), &fst) != 0) throw InputError(where + name + " " + file + ": " + std::strerror(errno));
        if (!S_ISREG(fst.st_mode)) throw InputError(where + name + " " + file + ": not a regular file");
    };
    const auto net = option("net-file");
    if (!net || split_sumo_list(*net).empty()) throw InputError(where + "names no net-file");
    cfg.net_file = resolve(split_sumo_list(*net).front());
    check_file("net-file", cfg.net_file);
    for (const auto& [name, files] : {std::pair{"route-files", &cfg.route_files}, std::pair{"additional-files", &cfg.additional_files}})
        if (const auto list = option(name))
            for (const auto& f : split_sumo_list(*list)) {
                files->push_back(resolve(f));
                check_file(name, files->back());
            }
    const auto time = [&](const std::string& name) -> std::optional<double> {
        const auto v = option(name);
        if (!v) return std::nullopt;
        const auto x = parse_time_s(*v);
        if (!x) throw InputError(where + name + " '" + *v + "' is not a number of seconds");
        return x;
    };
    cfg.begin_s = time("begin");
    cfg.end_s = time("end");
    if (cfg.end_s && *cfg.end_s == -1.0) cfg.end_s.reset();
    if (cfg.end_s && !(*cfg.end_s > cfg.begin_s.value_or(0.0)))
        throw InputError(where + "end " + format_number(*cfg.end_s) + " s is not after begin " +
                         format_number(cfg.begin_s.value_or(0.0)) + " s (nothing to run)");
    cfg.step_length_s = time("step-length");
    if (cfg.step_length_s && !(*cfg.step_length_s >= kMinStepLength_s && *cfg.step_length_s <= kMaxStepLength_s))
        throw InputError(where + "step-length " + format_number(*cfg.step_length_s) + " s is outside [" +
                         format_number(kMinStepLength_s) + ", " + format_number(kMaxStepLength_s) + "] s");
    for (const auto& [name, value] : options) {
        if (split_sumo_list(value).empty()) continue;
        if (name == "save-state.files")
            throw InputError(where + "save-state.files names files outside the run's --out; give save-state.times "
                                     "alone: the run writes the states into OUT/sumo/state_TIME.xml.gz");
        if (!sumo_output_file(name).empty()) cfg.outputs.push_back(name);
    }
    for (const auto& [name, value] : options)
        if (is_other_input_option(name))
            for (const auto& f : split_sumo_list(value)) cfg.other_input_files.push_back(resolve(f));
    for (const auto& [name, run_value] : {std::pair{"collision.action", "warn"}, std::pair{"collision.mingap-factor", "0"},
                                          std::pair{"output-prefix", ""}, std::pair{"random", "false"},
                                          std::pair{"error-log", ""}})
        if (const auto v = option(name); v && *v != run_value && !(name == std::string("random") && !is_true(*v)))
            cfg.replaced.emplace_back(name, *v);
    if (const auto v = option("seed")) {
        const auto seed = parse_integer(*v);
        if (!seed || *seed < 0 || static_cast<unsigned long long>(*seed) > kMaxSeed)
            throw InputError(where + "seed '" + *v + "' is not an integer in [0, " + std::to_string(kMaxSeed) + "]");
        cfg.seed = static_cast<unsigned long long>(*seed);
    }
    return cfg;
}

std::string sumo_output_file(const std::string& name) {
    static const std::map<std::string, std::string> kNamed{{"device.ssm.file", "ssm.xml"},
                                                           {"device.rerouting.output", "rerouting.xml"},
                                                           {"device.toc.file", "toc.xml"},
                                                           {"device.taxi.dispatch-algorithm.output", "taxi-dispatch.xml"},
                                                           {"device.taxi.idle-algorithm.output", "taxi-idle.xml"},
                                                           {"save-state.prefix", "state"},
                                                           // SUMO's log files (a break-it review: written beside
                                                           // the sumocfg, by every point of a sweep into one file)
                                                           {"log", "log.txt"},
                                                           {"message-log", "message-log.txt"}};
    if (const auto it = kNamed.find(name); it != kNamed.end()) return it->second;
    const auto ends_with = [&](const std::string& tail) {
        return name.size() > tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    if (!(ends_with("-output") || ends_with("-dump"))) return "";
    return name.substr(0, name.find('-')) + ".xml";
}

bool is_other_input_option(const std::string& name) {
    // With SUMO 1.15's synonyms (sumo --save-template): weight-files = w, weights; edgedata-files =
    // data-files; gui-settings-file = g.
    static const std::set<std::string> kInputs{"weight-files", "w", "weights", "load-state", "edgedata-files", "data-files",
                                               "gui-settings-file", "g", "astar.all-distances", "astar.landmark-distances",
                                               "device.ssm.filter-edges.input-file"};
    return kInputs.count(name) > 0;
}

std::vector<std::string> include_hrefs(const std::string& text) {
    static const std::regex include(R"(<include\s+href\s*=\s*["']([^"']+)["'])");
    std::vector<std::string> out;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), include); it != std::sregex_iterator(); ++it)
        out.push_back((*it)[1].str());
    return out;
}

namespace {
void add_included_files(const std::string& file, int depth, std::vector<std::string>& out) {
    std::optional<std::string> text;
    try {
        text = read_sumo_file_within(file, kMaxConfigBytes, "included file");
    } catch (const InputError&) {
        return;  // SUMO's to report: the file itself is summed
    }
    if (!text) return;  // above 16 MiB once inflated: not looked into (README), the file itself is summed
    const fs::path folder = fs::path(file).parent_path();
    for (const auto& href : include_hrefs(*text)) {
        const fs::path p(href);
        const std::string abs = (p.is_absolute() ? p : folder / p).lexically_normal().string();
        std::error_code ec;
        if (!fs::is_regular_file(abs, ec) || std::find(out.begin(), out.end(), abs) != out.end()) continue;
        out.push_back(abs);
        if (depth < kMaxIncludeDepth) add_included_files(abs, depth + 1, out);
    }
}

/// `line` without its XML comments; `in_comment` carries a comment still open at the line's end to
/// the next line (a review of the change: a commented-out <vType ... carFollowModel="EIDM"/> was
/// read as a declaration). Most lines have none: one search.
void drop_xml_comments(std::string& line, bool& in_comment) {
    if (!in_comment && line.find("<!--") == std::string::npos) return;
    std::string kept;
    for (std::size_t at = 0; at < line.size();) {
        if (in_comment) {
            const auto end = line.find("-->", at);
            if (end == std::string::npos) break;
            at = end + 3;
            in_comment = false;
        } else {
            const auto begin = line.find("<!--", at);
            kept.append(line, at, begin == std::string::npos ? std::string::npos : begin - at);
            if (begin == std::string::npos) break;
            at = begin + 4;
            in_comment = true;
        }
    }
    line = std::move(kept);
}

/// For declared_vtypes, a <vType ...> tag's emergencyDecel below its decel (SUMO's default 4.5 m/s^2
/// when it gives none, no vClass and has no children; a vClass's own default is not known here,
/// so then only a decel it gives counts), as `where` + the problem, or "". SUMO 1.15 warns ("should be higher
/// than decel"), and Debian's build, assertions on, aborted in MSCFModel::finalizeSpeed when such a
/// vehicle braked hard (exit 134, the run's staging folder left; a session's check: 1 of 3 seeds
/// of a plain flow of them, no AV needed). SUMO's default emergencyDecel is max(9, decel).
std::string emergency_decel_problem(const std::string& element, const std::string& where) {
    const auto attribute = [&](const char* name) -> std::optional<std::string> {
        const std::regex re(std::string(R"re(\s)re") + name + R"re(\s*=\s*["']\s*([^"']*?)\s*["'])re");
        std::smatch m;
        if (!std::regex_search(element, m, re)) return std::nullopt;
        return m[1].str();
    };
    const auto number = [](const std::optional<std::string>& text) -> std::optional<double> {
        if (!text) return std::nullopt;
        char* end = nullptr;
        const double x = std::strtod(text->c_str(), &end);
        if (end == text->c_str() || *end != '\0' || !std::isfinite(x)) return std::nullopt;
        return x;
    };
    const auto emergency = number(attribute("emergencyDecel"));
    if (!emergency) return "";
    auto decel = number(attribute("decel"));
    // SUMO's default only for a tag that closes itself: a <carFollowing-X decel=...> child may set
    // it (a review of the change: emergencyDecel 4 with a child's decel 3 was refused).
    const bool closes_itself = element.size() >= 2 && element.compare(element.size() - 2, 2, "/>") == 0;
    if (!decel && !attribute("vClass") && closes_itself) decel = 4.5;
    if (!decel || *emergency >= *decel) return "";
    return where + "emergencyDecel " + format_number(*emergency) + " m/s^2 is below decel " + format_number(*decel) +
           " m/s^2 (SUMO warns, and aborts on an assertion when such a vehicle brakes hard): "
           "give emergencyDecel >= decel";
}

/// For declared_vtypes, a line among the children of <vType id="`inside`">: a
/// <carFollowing-NAME> element there is its car-following model; its closing tag ends `inside`.
void note_car_following_element(const std::string& line, std::string& inside, const std::string& file,
                                DeclaredVTypes& out) {
    const auto close = line.find("</vType");
    const auto cf = line.find("<carFollowing-");
    if (cf != std::string::npos && (close == std::string::npos || cf < close)) {
        const auto begin = cf + std::string("<carFollowing-").size();
        const auto end = line.find_first_of(" \t/>", begin);
        out.car_follow_models[inside] = {line.substr(begin, end == std::string::npos ? std::string::npos : end - begin), file};
    }
    if (close != std::string::npos) inside.clear();
}
}  // namespace

std::vector<std::string> included_files(const std::string& file) {
    std::vector<std::string> out;
    add_included_files(file, 1, out);
    return out;
}

DeclaredVTypes declared_vtypes(const std::vector<std::string>& files, const std::string& prefix) {
    DeclaredVTypes out;
    std::set<std::string>& ids = out.prefixed_ids;
    std::string problem;  // the first vType attribute that is NaN, or an emergencyDecel below decel
    for (const auto& file : files) {
        try {
            SumoFileLines lines(file, "route or additional file");
            std::string open;  // a <vType tag whose '>' is on a later line: its lines so far
            std::string inside;  // the id of the <vType> whose children the lines are, or ""
            bool in_comment = false;  // an XML comment open at the end of the line before
            for (std::string line; lines.next(line);) {
                drop_xml_comments(line, in_comment);
                if (!open.empty()) {
                    open += " " + line;
                    if (line.find('>') == std::string::npos && open.size() < 65536) continue;
                    line = std::move(open);
                    open.clear();
                }
                const auto last = line.rfind("<vType");
                if (last != std::string::npos && line.find('>', last) == std::string::npos) {
                    open = line;  // completed by the next lines
                    continue;
                }
                if (!inside.empty()) note_car_following_element(line, inside, file, out);
                if (last == std::string::npos) continue;  // most lines: two searches
                for (auto at = line.find("<vType"); at != std::string::npos; at = line.find("<vType", at + 1)) {
                    static const std::regex id(R"(^<vType(Distribution)?\s[^>]*?\bid\s*=\s*["']([^"']*)["'])");
                    // A value that is NaN as a whole (strtod's "nan", any case, a sign or blanks
                    // around it); not "nan.png", and not the string attributes naming a vType "nan".
                    static const std::regex nan(R"re(\s([A-Za-z_][\w.:-]*)\s*=\s*["']\s*[+-]?nan\s*["'])re", std::regex::icase);
                    static const std::set<std::string> kStrings{"id", "vTypes", "imgFile", "osgFile", "name", "color",
                                                                "guiShape", "vClass", "emissionClass"};
                    std::smatch m;
                    const std::size_t end = line.find('>', at);
                    const std::string element = line.substr(at, end == std::string::npos ? std::string::npos : end - at + 1);
                    const bool named = std::regex_search(element, m, id);
                    if (named && m[2].str().rfind(prefix, 0) == 0) ids.insert(m[2].str());
                    if (named && m[1].str().empty()) {  // a <vType>, not a <vTypeDistribution>
                        static const std::regex model(R"re(\scarFollowModel\s*=\s*["']([^"']*)["'])re");
                        std::smatch mm;
                        if (std::regex_search(element, mm, model)) out.car_follow_models[m[2].str()] = {mm[1].str(), file};
                        static const std::regex lane_change(R"re(\slaneChangeModel\s*=\s*["']([^"']*)["'])re");
                        if (std::regex_search(element, mm, lane_change))
                            out.lane_change_models[m[2].str()] = {trimmed(mm[1].str()), file};
                        // Its children (a <carFollowing-NAME>) follow unless it closes itself.
                        inside = element.size() >= 2 && element.compare(element.size() - 2, 2, "/>") == 0 ? "" : m[2].str();
                        if (!inside.empty()) note_car_following_element(line.substr(at), inside, file, out);
                    }
                    for (std::sregex_iterator it(element.begin(), element.end(), nan), done; problem.empty() && it != done; ++it)
                        if (!kStrings.count((*it)[1].str()))
                            problem = file + ": vType '" + (named ? m[2].str() : std::string("?")) + "': " + (*it)[1].str() +
                                      " is not a number (SUMO asserts on it and aborts)";
                    if (problem.empty() && named && m[1].str().empty())
                        problem = emergency_decel_problem(element, file + ": vType '" + m[2].str() + "': ");
                }
            }
        } catch (const InputError&) {
        }
        if (!problem.empty()) throw InputError(problem);
    }
    return out;
}

std::string sumo_file_list(const std::vector<std::string>& files) {
    std::string list;
    for (const auto& f : files) list += (list.empty() ? "" : ",") + f;
    return list;
}

void write_sumocfg(const std::string& path, const std::string& net_file, const std::vector<std::string>& route_files,
                   const std::vector<std::string>& additional_files, double begin_s, double end_s, double step_length_s,
                   const std::vector<std::pair<std::string, std::string>>& extra) {
    std::ostringstream out;
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- written by learn2drive run (save-sumocfg option) -->\n"
        << "<configuration>\n    <input>\n        <net-file value=\"" << xml_escape(net_file) << "\"/>\n";
    if (!route_files.empty()) out << "        <route-files value=\"" << xml_escape(sumo_file_list(route_files)) << "\"/>\n";
    if (!additional_files.empty())
        out << "        <additional-files value=\"" << xml_escape(sumo_file_list(additional_files)) << "\"/>\n";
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

namespace {

/// Elements of an additional file whose attribute (second) names an output file SUMO writes.
/// `file_param`: the element is a <param key="file"> (an actuated traffic light's detector output).
bool is_output_attribute(const std::string& element, const std::string& attribute, bool file_param) {
    static const char* const kFileOutputs[] = {"e1Detector",   "inductionLoop", "e2Detector",         "laneAreaDetector",
                                               "e3Detector",   "entryExitDetector", "instantInductionLoop", "edgeData",
                                               "laneData",     "edgeRelations", "tazRelations",       "routeProbe",
                                               "vTypeProbe"};
    if (attribute == "output") return element == "calibrator";
    if (attribute == "dest") return element == "timedEvent";  // SaveTLSStates, SaveTLSSwitchTimes, ...
    if (attribute == "value") return file_param;
    if (attribute != "file") return false;
    return std::find(std::begin(kFileOutputs), std::end(kFileOutputs), element) != std::end(kFileOutputs);
}

/// The file name of an output, one name per distinct original file across the run's files
/// (`names`: each original's file name).
const std::string& output_name(const std::string& original, OutputNames& names) {
    auto it = names.find(original);
    if (it == names.end()) {
        const std::filesystem::path p(original);
        std::string name = p.filename().string();
        for (int k = 2; std::any_of(names.begin(), names.end(), [&](const auto& n) { return n.second == name; }); ++k)
            name = p.stem().string() + "-" + std::to_string(k) + p.extension().string();
        it = names.emplace(original, name).first;
    }
    return it->second;
}

/// One redirect_additional_outputs call: where outputs go, the names taken, and a count of the
/// copies made (an included file's copy is named after its includer's).
struct OutputRedirect {
    std::string output_dir;  ///< "" = each output by its bare file name, beside the file (localise_kept_outputs)
    OutputNames& names;
    int copies = 0;

    /// The path SUMO is to load for the additional file `path`: a rewritten copy at `copy_path`
    /// when it, or a file it includes (up to kMaxIncludeDepth deep), declares an output; else `path`.
    std::string file(const std::string& path, const std::string& copy_path, int depth);
    /// Rewrites the attributes of `node` and below; true when an output was redirected.
    bool rewrite(pt::ptree& node, const std::string& element, const std::filesystem::path& folder,
                 const std::string& copy_path, int depth);
};

bool OutputRedirect::rewrite(pt::ptree& node, const std::string& element, const std::filesystem::path& folder,
                             const std::string& copy_path, int depth) {
    bool redirected = false;
    for (auto& [name, child] : node) {
        if (name == "<xmlcomment>") continue;
        if (name != "<xmlattr>") {
            redirected = rewrite(child, name, folder, copy_path, depth) || redirected;
            continue;
        }
        const bool file_param = element == "param" && child.get<std::string>("key", "") == "file";
        for (auto& [attribute, value] : child) {
            const std::string v = value.get_value<std::string>();
            if (v.empty() || v == "NUL" || v == "/dev/null") continue;
            const bool output = is_output_attribute(element, attribute, file_param);
            if (!output && (output_dir.empty() || (attribute != "file" && attribute != "href"))) continue;
            const std::string absolute = std::filesystem::path(v).is_absolute() ? v : (folder / v).lexically_normal().string();
            std::string now = absolute;
            if (output && output_dir.empty()) {
                now = output_name(absolute, names);
                redirected = redirected || now != v;
                value.put_value(now);
                continue;
            }
            if (output) {
                now = output_dir + "/" + output_name(absolute, names);
            } else if (element == "include" && attribute == "href" && depth < kMaxIncludeDepth) {
                now = file(absolute, copy_path + "-include" + std::to_string(++copies) + ".xml", depth + 1);
            }
            redirected = redirected || now != absolute;
            value.put_value(now);
        }
    }
    return redirected;
}

std::string OutputRedirect::file(const std::string& path, const std::string& copy_path, int depth) {
    std::error_code ec;
    // A file that cannot be read here is SUMO's to report; one above the size cap is passed as it is.
    if (!std::filesystem::is_regular_file(path, ec) || std::filesystem::file_size(path, ec) > kMaxConfigBytes || ec)
        return path;
    bool compressed = false;
    // Above the cap once inflated: passed as it is, as a plain file above it (a review of the
    // change: a 19 MB gzipped additional file ended the run that SUMO loads).
    std::optional<std::string> content = read_sumo_file_within(path, kMaxConfigBytes, "additional file", &compressed);
    if (!content) return path;
    std::istringstream text(std::move(*content));
    pt::ptree tree;
    try {
        pt::read_xml(text, tree);
    } catch (const pt::xml_parser_error& e) {
        throw InputError(path + ": not well-formed XML (line " + std::to_string(e.line()) + ": " + e.message() + ")");
    }
    if (!rewrite(tree, "", std::filesystem::path(path).parent_path(), copy_path, depth)) return path;
    std::ostringstream out;
    pt::write_xml(out, tree);
    write_file_atomically(copy_path, compressed ? gzip_bytes(out.str()) : out.str());
    return copy_path;
}

}  // namespace

std::string redirect_additional_outputs(const std::string& path, const std::string& output_dir,
                                        const std::string& copy_path, OutputNames& names) {
    if (output_dir.empty()) throw InternalError("redirect_additional_outputs: no output folder");
    OutputRedirect redirect{output_dir, names};
    return redirect.file(path, copy_path, 0);
}

void localise_kept_outputs(const std::string& path, OutputNames& names) {
    OutputRedirect redirect{"", names};
    redirect.file(path, path, kMaxIncludeDepth);  // in place; includes are kept files of their own
}

}  // namespace l2d
