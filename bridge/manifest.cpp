#include "bridge/manifest.h"

#include "common/atomic_file.h"

#include "common/format.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <sstream>

namespace l2d {

std::string utc_now_iso8601() {
    const auto now = std::chrono::system_clock::now();
    const std::time_t t = std::chrono::system_clock::to_time_t(now);
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                  tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
    return buf;
}

std::string json_escape(const std::string& text) {
    std::string out = "\"";
    for (char c : text) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char buf[8];
                    std::snprintf(buf, sizeof buf, "\\u%04x", c);
                    out += buf;
                } else {
                    out += c;
                }
        }
    }
    return out + "\"";
}

void write_manifest(const std::string& path, const Manifest& manifest) {
    std::ostringstream out;
    out << "{\n";
    for (const auto& [key, value] : manifest.fields) out << "  " << json_escape(key) << ": " << json_escape(value) << ",\n";
    for (const auto& [key, value] : manifest.numbers)
        out << "  " << json_escape(key) << ": " << (std::isfinite(value) ? format_number(value) : "null") << ",\n";
    const auto object = [&out](const std::map<std::string, std::string>& entries) {
        bool first = true;
        for (const auto& [key, value] : entries) {
            out << (first ? "\n" : ",\n") << "    " << json_escape(key) << ": " << json_escape(value);
            first = false;
        }
        out << "\n  }";
    };
    out << "  \"options\": {";
    object(manifest.options);
    out << ",\n  \"paths_as_given\": {";
    object(manifest.paths_as_given);
    out << "\n}\n";
    write_file_atomically(path, out.str());
}

}  // namespace l2d
