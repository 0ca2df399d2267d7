// manifest.json of a run: every option (name -> value as text), engine, true dt, seed, SUMO
// version, git commit, start and end time (UTC, ISO 8601), outcome, and the input paths as the
// user wrote them (paths_as_given; the options hold them absolute). Written atomically.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace l2d {

struct Manifest {
    std::map<std::string, std::string> options;
    std::vector<std::pair<std::string, std::string>> fields;  ///< further top-level string fields, in order
    std::vector<std::pair<std::string, double>> numbers;      ///< further top-level numbers, in order
    /// Input path options as the user wrote them, where that differs from the absolute path in options.
    std::map<std::string, std::string> paths_as_given;
};

std::string utc_now_iso8601();
std::string json_escape(const std::string& text);
void write_manifest(const std::string& path, const Manifest& manifest);

}  // namespace l2d
