// Helpers shared by the bridge tests: running the CLI as a child process, and running a scenario
// in-process through the same co-simulation loop the CLI uses.
#pragma once

#include "bridge/cosim.h"
#include "bridge/run.h"
#include "bridge/engine.h"
#include "bridge/lead_profile.h"
#include "bridge/scenario.h"
#include "bridge/summary.h"
#include "controller/registry.h"

#include <sys/types.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace l2d::test {

struct CliResult {
    int exit_code = -1;
    std::string out, err;
};

/// A learn2drive child process (no shell), stdout/stderr into files in `log_dir`; it can be
/// signalled before wait().
struct Child {
    pid_t pid = -1;
    std::filesystem::path out, err;
    /// Waits; returns the exit code, or 128 + signal.
    int wait();
};
Child start_cli(const std::vector<std::string>& args, const std::filesystem::path& log_dir);

/// Runs the learn2drive binary with `args` (no shell) to its end, capturing stdout and stderr.
CliResult run_cli(const std::vector<std::string>& args);

/// A fresh empty directory under the test's working directory.
std::filesystem::path fresh_dir(const std::string& name);
std::string read_file(const std::filesystem::path& path);
void write_text(const std::filesystem::path& path, const std::string& text);
/// Files (recursively) below dir; empty when dir does not exist.
std::vector<std::string> files_in(const std::filesystem::path& dir);
/// Whether Debian's python3 can import matplotlib (the plot tests skip without it).
bool have_matplotlib();

/// Records every tick's samples (t, vehicle) in memory.
class RecordingSink final : public MetricsSink {
public:
    void record(double t_s, std::span<const VehicleSample> samples) override {
        t.push_back(t_s);
        ticks.emplace_back(samples.begin(), samples.end());
    }
    std::vector<double> t;
    std::vector<std::vector<VehicleSample>> ticks;
};

struct InProcessRun {
    CoSimResult result;
    RecordingSink record;
    std::vector<VehicleSummary> summary;
    VehicleTable vehicles;
    double dt_s = 0;
};

/// Runs `scenario` through the run library (bridge/run.h, no files) on engine `engine_name`
/// with controller `controller` for every AV. Lead and replayed vehicles carry their profiles.
InProcessRun run_in_process(const ScenarioSpec& scenario, const std::string& engine_name,
                            const std::string& controller, bool safety_filter,
                            const ControllerConfig& controller_config = {});

/// A piecewise-linear lead profile from (t, v) knots.
LeadProfile make_profile(const std::vector<std::pair<double, double>>& knots);
std::shared_ptr<const LeadProfile> make_shared_profile(const std::vector<std::pair<double, double>>& knots);

}  // namespace l2d::test
