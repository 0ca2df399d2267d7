#include "tools/ring/ring_benchmark.h"

#include "bridge/run.h"
#include "bridge/timespace_sink.h"
#include "bridge/engine.h"
#include "bridge/scenario.h"
#include "common/error.h"
#include "controller/idm.h"

#include <numbers>
#include <optional>

namespace l2d {

double ring_uniform_flow_speed_mps(double ring_length_m, int vehicles) {
    return idm_equilibrium_speed_mps(IdmParams{}, ring_length_m / vehicles - kVehicleLength_m);
}

std::vector<RingCase> ring_cases(const RingBenchmarkConfig& config, double uniform_flow_speed_mps) {
    std::vector<RingCase> cases;
    RingCase human{"human (IDM)", "idm", {}, false};
    cases.push_back(human);
    RingCase fs{"FollowerStopper", "follower_stopper", {}, true};
    fs.config.params["r_mps"] = config.follower_stopper_ratio * uniform_flow_speed_mps;
    cases.push_back(fs);
    cases.push_back(RingCase{"PI with saturation", "pi_saturation", {}, true});
    if (ControllerRegistry::instance().contains("lstm")) {
        const std::pair<const char*, double> phis[] = {
            {"0", 0.0}, {"pi/4", std::numbers::pi / 4}, {"pi/2", std::numbers::pi / 2}};
        for (const auto& [name, phi] : phis) {
            RingCase c{std::string("LSTM phi=") + name, "lstm", {}, true};
            c.config.phi_rad = phi;
            c.config.model_path = config.model_path;
            cases.push_back(c);
        }
    }
    return cases;
}

ScenarioSpec ring_scenario(const RingBenchmarkConfig& config, double ring_length_m, unsigned long long seed) {
    ScenarioOptions opt;
    opt.vehicles = config.vehicles;
    opt.ring_length_m = ring_length_m;
    opt.duration_s = config.duration_s;
    opt.perturbation_m = config.perturbation_m;
    opt.seed = seed;
    opt.av_positions = {1};
    opt.av_positions_given = true;
    try {
        return ScenarioRegistry::instance().create("ring", opt);
    } catch (const InputError& e) {
        std::string message = e.what();
        const std::string run_option = "--ring-length:";
        if (message.rfind(run_option, 0) == 0) message = "--rings:" + message.substr(run_option.size());
        throw InputError(message);
    }
}

RingRunResult run_ring_case(const RingBenchmarkConfig& config, double ring_length_m, const std::string& engine_name,
                            const RingCase& c, unsigned long long seed, const std::string& timespace_csv) {
    const ScenarioSpec scenario = ring_scenario(config, ring_length_m, seed);
    RunSpec spec;
    spec.scenario = scenario;
    spec.controller = c.controller;
    spec.controller_config = c.config;
    spec.engine = engine_name;
    spec.engine_options.seed = seed;
    spec.engine_options.work_dir = config.work_dir;
    spec.loop.safety_filter = c.safety_filter;
    spec.loop.seed = seed;
    spec.loop.av_activation_s = config.av_start_s;
    // Interventions over the metrics window, as `run --metrics-from` counts them (a break-it review:
    // the table's "metrics over [60, 120] s" had PI's 2232 from av-start on, run's 1800); collisions
    // over the whole run.
    spec.loop.metrics_from_s = config.window_start_s;
    spec.print = false;
    std::optional<RingMetricsSink> metrics;
    std::optional<TimeSpaceSink> timespace;
    spec.extra_sinks = [&](const VehicleTable& vehicles, double dt_s) {
        std::vector<MetricsSink*> sinks{&metrics.emplace(scenario, dt_s, config.window_start_s)};
        if (!timespace_csv.empty()) sinks.push_back(&timespace.emplace(timespace_csv, vehicles, scenario, false, 0.5));
        return sinks;
    };
    const CoSimResult result = run(std::move(spec)).loop;
    if (timespace) timespace->commit();
    RingRunResult r;
    r.ring_length_m = ring_length_m;
    r.engine = engine_name;
    r.label = c.label;
    r.seed = seed;
    r.metrics = metrics->finish();
    r.collisions = result.total_collisions();
    for (long long k : result.window_interventions) r.interventions += k;
    r.dt_s = result.dt_s;
    return r;
}

}  // namespace l2d
