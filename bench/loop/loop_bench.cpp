// Cost per vehicle-step of the full co-simulation loop (state reads, AV control, safety filter,
// timeseries logging, summary) against bare engine stepping, on rings of 22, 200 and 1000
// vehicles (260 m per 22 vehicles), both measured in the same run. Prints the ratio
// full / bare for each ring (target for SUMO: <= 1.5) and Euler vehicle-steps per second.
//   build/bench/loop/loop_bench [--benchmark_min_time=2]
#include "bridge/run.h"
#include "bridge/engine.h"
#include "bridge/scenario.h"
#include "bridge/summary.h"
#include "bridge/timeseries_writer.h"
#include "controller/registry.h"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <unistd.h>

namespace {

constexpr int kTicks = 300;  // ~10 s of simulated time per iteration

l2d::ScenarioSpec ring(int vehicles) {
    l2d::ScenarioOptions opt;
    opt.vehicles = vehicles;
    opt.ring_length_m = 260.0 * vehicles / 22.0;
    opt.duration_s = 3600;  // the route must outlast every iteration
    return l2d::ScenarioRegistry::instance().create("ring", opt);
}

std::string work_dir() {
    static const std::string dir = [] {
        auto p = std::filesystem::temp_directory_path() / ("l2d-bench-" + std::to_string(getpid()));
        std::filesystem::create_directories(p);
        return p.string();
    }();
    return dir;
}

/// Per iteration: loads `scenario` (untimed), then times kTicks bare engine steps; items are
/// vehicle-steps of `vehicles` vehicles.
void time_bare_steps(benchmark::State& state, const std::string& engine_name, const l2d::ScenarioSpec& scenario,
                     long long vehicles) {
    l2d::EngineOptions opt;
    opt.work_dir = work_dir();
    auto engine = l2d::EngineRegistry::instance().create(engine_name, opt);
    for (auto _ : state) {
        state.PauseTiming();
        engine->load(scenario);
        state.ResumeTiming();
        for (int k = 0; k < kTicks; ++k) engine->step();
    }
    engine->close();
    state.SetItemsProcessed(state.iterations() * kTicks * vehicles);
}

void bare_step(benchmark::State& state, const std::string& engine_name) {
    const l2d::ScenarioSpec scenario = ring(static_cast<int>(state.range(0)));
    time_bare_steps(state, engine_name, scenario, static_cast<long long>(scenario.size()));
}

/// Wall time from the first tick the loop hands its sinks to the last (the loop without load and commit).
class TickClock final : public l2d::MetricsSink {
public:
    void record(double, std::span<const l2d::VehicleSample>) override {
        const auto now = std::chrono::steady_clock::now();
        if (!started_) first_ = now;
        started_ = true;
        last_ = now;
    }
    double seconds() const { return std::chrono::duration<double>(last_ - first_).count(); }

private:
    bool started_ = false;
    std::chrono::steady_clock::time_point first_, last_;
};

/// The whole loop through the run library (bridge/run.h), timeseries and summary on, timed over
/// the ticks only (manual time: engine start-up and the output commit are not counted).
void full_loop(benchmark::State& state, const std::string& engine_name) {
    const l2d::ScenarioSpec scenario = ring(static_cast<int>(state.range(0)));
    for (auto _ : state) {
        l2d::RunSpec spec;
        spec.scenario = scenario;
        spec.scenario.duration_s = kTicks * (engine_name == "sumo" ? 0.033 : 1.0 / 30.0);
        spec.engine = engine_name;
        spec.engine_options.work_dir = work_dir();
        spec.out_dir = work_dir() + "/out";
        spec.print = false;
        TickClock clock;
        spec.extra_sinks = [&clock](const l2d::VehicleTable&, double) { return std::vector<l2d::MetricsSink*>{&clock}; };
        const auto result = l2d::run(std::move(spec));
        benchmark::DoNotOptimize(result.loop.ticks);
        state.SetIterationTime(clock.seconds());
    }
    state.SetItemsProcessed(state.iterations() * kTicks * static_cast<long long>(scenario.size()));
}

/// A three-lane ring road of n simultaneous vehicles (30 m per vehicle and lane) with lane changes,
/// 5 % of them LSTM AVs (phi = pi/2) by seeded penetration: the multi-lane SUMO road of the scale
/// target (issue 12 point 6).
l2d::ScenarioSpec multilane_road(int vehicles) {
    l2d::ScenarioOptions opt;
    opt.vehicles = vehicles;
    opt.lanes = 3;
    opt.ring_length_m = 30.0 * std::ceil(vehicles / 3.0);
    opt.duration_s = 3600;
    opt.av_rule.penetration = 0.05;
    opt.av_rule.seed = 1;
    return l2d::ScenarioRegistry::instance().create("ring2", opt);
}

/// Bare SUMO: load the road, then only Simulation::step() (through the engine's step()).
void road_bare(benchmark::State& state) {
    time_bare_steps(state, "sumo", multilane_road(static_cast<int>(state.range(0))), state.range(0));
}

/// The full loop on the same road through the run library: road read every tick (leaders by
/// getLeader), 5 % LSTM AVs with the safety filter, summary, timeseries every 1 s.
void road_full(benchmark::State& state) {
    const l2d::ScenarioSpec scenario = multilane_road(static_cast<int>(state.range(0)));
    long long avs = 0;
    for (auto _ : state) {
        l2d::RunSpec spec;
        spec.scenario = scenario;
        spec.scenario.duration_s = kTicks * 0.033;
        spec.controller = "lstm";
        spec.controller_config.phi_rad = 1.5707963267948966;
        spec.engine_options.work_dir = work_dir();
        spec.out_dir = work_dir() + "/road-out";
        spec.timeseries_every_s = 1.0;
        spec.print = false;
        TickClock clock;
        spec.extra_sinks = [&clock](const l2d::VehicleTable&, double) { return std::vector<l2d::MetricsSink*>{&clock}; };
        const auto result = l2d::run(std::move(spec));
        avs = 0;
        for (const auto& v : result.vehicles) avs += v.role == l2d::Role::Av;
        state.SetIterationTime(clock.seconds());
    }
    state.counters["avs"] = static_cast<double>(avs);
    state.SetItemsProcessed(state.iterations() * kTicks * static_cast<long long>(state.range(0)));
}

/// Console output plus a record of each benchmark's time per vehicle-step.
class RatioReporter : public benchmark::ConsoleReporter {
public:
    void ReportRuns(const std::vector<Run>& runs) override {
        ConsoleReporter::ReportRuns(runs);
        for (const auto& run : runs) {
            auto it = run.counters.find("items_per_second");
            if (it != run.counters.end()) ns_per_item[run.benchmark_name()] = 1e9 / it->second.value;
        }
    }
    std::map<std::string, double> ns_per_item;
};

}  // namespace

BENCHMARK_CAPTURE(bare_step, sumo, std::string("sumo"))->Arg(22)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(full_loop, sumo, std::string("sumo"))->Arg(22)->Arg(200)->Arg(1000)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(road_bare)->Arg(1000)->Arg(5000)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(road_full)->Arg(1000)->Arg(5000)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(bare_step, euler, std::string("euler"))->Arg(22)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(full_loop, euler, std::string("euler"))->Arg(22)->Arg(200)->Arg(1000)->UseManualTime()->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    RatioReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    std::cout << "\nper vehicle-step (same run):\n"
              << "engine  vehicles  bare_ns  full_loop_ns  full/bare  vehicle-steps/s (full loop)\n";
    for (const std::string engine : {"sumo", "euler"})
        for (int n : {22, 200, 1000}) {
            const std::string suffix = "/" + std::to_string(n);
            const auto bare = reporter.ns_per_item.find("bare_step/" + engine + suffix);
            const auto full = reporter.ns_per_item.find("full_loop/" + engine + suffix);
            if (bare == reporter.ns_per_item.end() || full == reporter.ns_per_item.end()) continue;
            std::printf("%-7s %8d %8.1f %13.1f %10.2f %16.3g\n", engine.c_str(), n, bare->second, full->second,
                        full->second / bare->second, 1e9 / full->second);
        }
    for (int n : {1000, 5000}) {
        const std::string suffix = "/" + std::to_string(n);
        auto find = [&](const std::string& prefix) {
            for (const auto& [name, ns] : reporter.ns_per_item)
                if (name.rfind(prefix + suffix, 0) == 0) return ns;
            return -1.0;
        };
        const double bare = find("road_bare"), full = find("road_full");
        if (bare > 0 && full > 0)
            std::printf("sumo 3-lane road, %d vehicles, 5 %% LSTM AVs: bare %.1f ns, full loop %.1f ns per vehicle-step, "
                        "full/bare %.2f (target <= 1.3)\n",
                        n, bare, full, full / bare);
    }
    std::filesystem::remove_all(work_dir());
    benchmark::Shutdown();
    return 0;
}
