#include "tests/bridge/test_util.h"

#include "common/process.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace l2d::test {
namespace fs = std::filesystem;

int Child::wait() { return pid < 0 ? -1 : wait_process(pid).code(); }

Child start_cli(const std::vector<std::string>& args, const fs::path& log_dir) {
    fs::create_directories(log_dir);
    Child c;
    c.out = log_dir / "stdout";
    c.err = log_dir / "stderr";
    ProcessSpec spec{{L2D_CLI}, c.out.string()};
    spec.argv.insert(spec.argv.end(), args.begin(), args.end());
    spec.stderr_path = c.err.string();
    c.pid = start_process(spec);
    return c;
}

CliResult run_cli(const std::vector<std::string>& args) {
    const fs::path log_dir = fs::temp_directory_path() / ("l2d-cli-" + std::to_string(getpid()));
    Child c = start_cli(args, log_dir);
    CliResult r;
    r.exit_code = c.wait();
    r.out = read_file(c.out);
    r.err = read_file(c.err);
    std::error_code ec;
    fs::remove_all(log_dir, ec);  // the child's stdout/stderr are read; leave nothing in /tmp
    return r;
}

bool have_matplotlib() {
    return run_process({{"/usr/bin/python3", "-c", "import matplotlib"}, "/dev/null"}) == 0;
}

fs::path fresh_dir(const std::string& name) {
    const fs::path p = fs::current_path() / ("tmp-" + name);
    fs::remove_all(p);
    return p;
}

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void write_text(const fs::path& path, const std::string& text) {
    fs::create_directories(path.parent_path());
    std::ofstream(path, std::ios::binary) << text;
}

std::vector<std::string> files_in(const fs::path& dir) {
    std::vector<std::string> out;
    std::error_code ec;
    if (!fs::exists(dir, ec)) return out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) out.push_back(e.path().string());
    return out;
}

InProcessRun run_in_process(const ScenarioSpec& scenario, const std::string& engine_name, const std::string& controller,
                            bool safety_filter, const ControllerConfig& controller_config) {
    RunSpec spec;
    spec.scenario = scenario;
    spec.engine = engine_name;
    spec.controller = controller;
    spec.controller_config = controller_config;
    spec.loop.safety_filter = safety_filter;
    spec.print = false;
    InProcessRun run;
    spec.extra_sinks = [&run](const VehicleTable&, double) { return std::vector<MetricsSink*>{&run.record}; };
    RunResult r = l2d::run(std::move(spec));
    run.result = r.loop;
    run.summary = r.summary;
    run.vehicles = r.vehicles;
    run.dt_s = r.dt_s;
    return run;
}

LeadProfile make_profile(const std::vector<std::pair<double, double>>& knots) {
    std::vector<double> t, v;
    for (const auto& [tk, vk] : knots) {
        t.push_back(tk);
        v.push_back(vk);
    }
    return LeadProfile(t, v, "test profile");
}

}  // namespace l2d::test

namespace l2d::test {
std::shared_ptr<const LeadProfile> make_shared_profile(const std::vector<std::pair<double, double>>& knots) {
    return std::make_shared<const LeadProfile>(make_profile(knots));
}
}  // namespace l2d::test
