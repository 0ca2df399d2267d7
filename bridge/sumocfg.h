// A user's SUMO configuration (.sumocfg), read for what the bridge must know before SUMO loads
// it: the files it names (each must be a readable file; paths are relative to the .sumocfg's
// folder, as SUMO takes them) and its time settings. SUMO itself parses the whole file when it
// loads; this reader only takes `<name value="..."/>` elements of the options below.
//   input: net-file, route-files, additional-files (comma- or space-separated lists)
//   time:  begin, end, step-length [s]
//   random_number: seed (an integer in [0, 2147483647]; `run` uses it when --seed is not given)
// write_sumocfg() writes a runnable .sumocfg (the inverse, for --save-sumocfg).
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace l2d {

struct SumoConfig {
    std::string path;                           ///< the .sumocfg as given
    std::string net_file;                       ///< absolute
    std::vector<std::string> route_files;       ///< absolute
    std::vector<std::string> additional_files;  ///< absolute
    std::optional<double> begin_s, end_s, step_length_s;
    std::optional<unsigned long long> seed;     ///< random_number: seed (SUMO's default 23423 when absent)
};

/// Reads and checks `path` (a regular file of at most 16 MiB with a <configuration> root, a
/// net-file, every named file present). Throws InputError("--sumocfg PATH: <problem>").
SumoConfig read_sumocfg(const std::string& path);

/// Writes a .sumocfg naming the given files (absolute paths), begin/end [s], step length [s]
/// and the extra options as `name value` pairs (without leading dashes). Atomic.
void write_sumocfg(const std::string& path, const std::string& net_file, const std::vector<std::string>& route_files,
                   const std::vector<std::string>& additional_files, double begin_s, double end_s, double step_length_s,
                   const std::vector<std::pair<std::string, std::string>>& extra);

}  // namespace l2d
