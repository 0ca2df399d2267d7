// Cost per vehicle-step of the full co-simulation loop (state reads, AV control, safety filter,
// timeseries logging, summary) against bare engine stepping, on rings of 22, 200 and 1000
// vehicles (260 m per 22 vehicles), both measured in the same run and both in process CPU time
// (the machines are shared: wall time would count other processes). Prints the ratio
// full / bare for each ring (target for SUMO: <= 1.5) and Euler vehicle-steps per second.
// The road benchmarks (road_*: a three-lane ring road of 1,000 and 5,000 vehicles, 5 % AVs) print
// full / bare against the issue 12 target (<= 1.3); on a shared machine run them with repetitions
// that alternate (README, Benchmarks; bench/loop/instructions.sh counts instructions instead):
//   build/bench/loop/loop_bench [--benchmark_min_time=2]
//   build/bench/loop/loop_bench --benchmark_filter='road_bare|road_full' --benchmark_repetitions=5
//       --benchmark_enable_random_interleaving=true      (one command line)
#include "bridge/run.h"
#include "bridge/engine.h"
#include "bridge/scenario.h"
#include "bridge/summary.h"
#include "bridge/timeseries_writer.h"
#include "controller/registry.h"

#include <libsumo/libsumo.h>

#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <cmath>
#include <filesystem>
#include <functional>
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

/// Work after every timed step: made (untimed) by a TickWorkMaker once the road is loaded.
using TickWork = std::function<void()>;
using TickWorkMaker = std::function<TickWork()>;

/// Per iteration: loads `scenario` (untimed), then times kTicks bare engine steps, each followed
/// by `make_work()`'s work when given; items are vehicle-steps of `vehicles` vehicles.
void time_bare_steps(benchmark::State& state, const std::string& engine_name, const l2d::ScenarioSpec& scenario,
                     long long vehicles, const TickWorkMaker& make_work = {}) {
    l2d::EngineOptions opt;
    opt.work_dir = work_dir();
    auto engine = l2d::EngineRegistry::instance().create(engine_name, opt);
    for (auto _ : state) {
        state.PauseTiming();
        engine->load(scenario);
        engine->step();  // the first tick (insertions) is not timed, as in the loops (TickClock)
        const TickWork work = make_work ? make_work() : TickWork{};
        state.ResumeTiming();
        for (int k = 1; k < kTicks; ++k) {
            engine->step();
            if (work) work();
        }
    }
    engine->close();
    state.SetItemsProcessed(state.iterations() * kTicks * vehicles);
}

void bare_step(benchmark::State& state, const std::string& engine_name) {
    const l2d::ScenarioSpec scenario = ring(static_cast<int>(state.range(0)));
    time_bare_steps(state, engine_name, scenario, static_cast<long long>(scenario.size()));
}

/// This process's CPU time [s]. Both sides of every ratio are timed with it (the bare runs by
/// MeasureProcessCPUTime, the loops by TickClock): the machines are shared, and wall time on a
/// loaded machine counts other processes' work. libsumo and the loop run on one thread.
double process_cpu_s() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// CPU time from the first tick the loop hands its sinks to the last (the loop without load and commit).
class TickClock final : public l2d::MetricsSink {
public:
    void record(double, std::span<const l2d::VehicleSample>) override {
        const double now = process_cpu_s();
        if (!started_) first_ = now;
        started_ = true;
        last_ = now;
    }
    l2d::RoadReads reads_at(double) const override { return l2d::RoadReads::none(); }  // reads nothing
    double seconds() const { return last_ - first_; }

private:
    bool started_ = false;
    double first_ = 0, last_ = 0;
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

/// Bare stepping on the same road plus one libsumo getter for every vehicle every tick: the
/// cost of each call the SUMO engine's read_road makes (read_road: bridge/sumo_engine_impl.inc).
/// road_getter/<vehicles>/<k>, k indexing kGetters.
using Getter = void (*)(const std::string&);
const std::pair<const char*, Getter> kGetters[] = {
    {"none", [](const std::string&) {}},
    {"getDistance", [](const std::string& id) { benchmark::DoNotOptimize(libsumo::Vehicle::getDistance(id)); }},
    {"getSpeed", [](const std::string& id) { benchmark::DoNotOptimize(libsumo::Vehicle::getSpeed(id)); }},
    {"getFuelConsumption",
     [](const std::string& id) { benchmark::DoNotOptimize(libsumo::Vehicle::getFuelConsumption(id)); }},
    {"getLaneIndex", [](const std::string& id) { benchmark::DoNotOptimize(libsumo::Vehicle::getLaneIndex(id)); }},
    {"getLeader", [](const std::string& id) { benchmark::DoNotOptimize(libsumo::Vehicle::getLeader(id, 1000.0)); }},
};

void road_getter(benchmark::State& state) {
    const Getter get = kGetters[state.range(1)].second;
    time_bare_steps(state, "sumo", multilane_road(static_cast<int>(state.range(0))), state.range(0), [get] {
        return [get, ids = libsumo::Vehicle::getIDList()] {
            for (const std::string& id : ids) get(id);
        };
    });
    state.SetLabel(kGetters[state.range(1)].first);
}

/// The five state values read_road takes per vehicle (distance, speed, acceleration, fuel rate,
/// lane), read after every step either by direct calls (mode 0) or through libsumo variable
/// subscriptions and getAllSubscriptionResults() (mode 1): is a subscription cheaper?
void road_state_reads(benchmark::State& state) {
    const bool subscribed = state.range(1) == 1;
    double sum = 0;
    time_bare_steps(state, "sumo", multilane_road(static_cast<int>(state.range(0))), state.range(0), [subscribed, &sum] {
        const std::vector<std::string> ids = libsumo::Vehicle::getIDList();
        if (!subscribed)
            return TickWork([ids, &sum] {
                for (const std::string& id : ids)
                    sum += libsumo::Vehicle::getDistance(id) + libsumo::Vehicle::getSpeed(id) +
                           libsumo::Vehicle::getAcceleration(id) + libsumo::Vehicle::getFuelConsumption(id) +
                           libsumo::Vehicle::getLaneIndex(id);
            });
        const std::vector<int> vars = {libsumo::VAR_DISTANCE, libsumo::VAR_SPEED, libsumo::VAR_ACCELERATION,
                                       libsumo::VAR_FUELCONSUMPTION, libsumo::VAR_LANE_INDEX};
        for (const std::string& id : ids) libsumo::Vehicle::subscribe(id, vars);
        return TickWork([&sum] {
            for (const auto& [id, values] : libsumo::Vehicle::getAllSubscriptionResults())
                for (const auto& [var, value] : values)  // lane index is a TraCIInt: counted, not read
                    if (const auto* d = dynamic_cast<const libsumo::TraCIDouble*>(value.get())) sum += d->value;
        });
    });
    benchmark::DoNotOptimize(sum);
    state.SetLabel(subscribed ? "subscription" : "direct calls");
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
        spec.controller = state.range(1) == 1 ? "idm" : "lstm";
        if (state.range(1) == 2) spec.scenario.av_rule.penetration = 0.0;  // humans only: the same traffic as bare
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
            // With --benchmark_repetitions the ratios use the medians (this VM's figures vary 5-20 %).
            if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "median") continue;
            auto it = run.counters.find("items_per_second");
            if (it != run.counters.end()) ns_per_item[run.run_name.str()] = 1e9 / it->second.value;
        }
    }
    std::map<std::string, double> ns_per_item;
};

}  // namespace

BENCHMARK_CAPTURE(bare_step, sumo, std::string("sumo"))->Arg(22)->Arg(200)->Arg(1000)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(full_loop, sumo, std::string("sumo"))->Arg(22)->Arg(200)->Arg(1000)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(road_bare)->Arg(1000)->Arg(5000)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(road_getter)->ArgsProduct({{1000}, {0, 1, 2, 3, 4, 5}})->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(road_state_reads)->ArgsProduct({{1000}, {0, 1}})->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(road_full)->ArgsProduct({{1000, 5000}, {0}})->Args({1000, 1})->Args({1000, 2})->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_CAPTURE(bare_step, euler, std::string("euler"))->Arg(22)->Arg(200)->Arg(1000)->MeasureProcessCPUTime()->Unit(benchmark::kMillisecond);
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
                if (name.rfind(prefix + "/", 0) == 0) return ns;
            return -1.0;
        };
        const double bare = find("road_bare" + suffix), full = find("road_full" + suffix + "/0") ;
        if (bare > 0 && full > 0)
            std::printf("sumo 3-lane road, %d vehicles, 5 %% LSTM AVs: bare %.1f ns, full loop %.1f ns per vehicle-step, "
                        "full/bare %.2f (target <= 1.3)\n",
                        n, bare, full, full / bare);
        const double humans = find("road_full" + suffix + "/2");
        if (bare > 0 && humans > 0)
            std::printf("sumo 3-lane road, %d vehicles, no AV (the loop's reads and outputs alone): full loop %.1f ns, "
                        "full/bare %.2f\n",
                        n, humans, humans / bare);
        const double idm = find("road_full" + suffix + "/1");
        if (bare > 0 && idm > 0)
            std::printf("sumo 3-lane road, %d vehicles, the same AVs driven by idm: full loop %.1f ns, full/bare %.2f\n", n,
                        idm, idm / bare);
        for (int mode : {0, 1}) {
            const double reads = find("road_state_reads" + suffix + "/" + std::to_string(mode)), none = find("road_getter" + suffix + "/0");
            if (reads > 0 && none > 0)
                std::printf("  five state values by %-13s %7.1f ns per vehicle-step (minus bare)\n",
                            mode == 0 ? "direct calls" : "subscription", reads - none);
        }
        for (std::size_t k = 1; bare > 0 && k < std::size(kGetters); ++k) {
            const double with = find("road_getter" + suffix + "/" + std::to_string(k)), none = find("road_getter" + suffix + "/0");
            if (with > 0 && none > 0)
                std::printf("  libsumo %-20s %7.1f ns per vehicle-step (bare + the call, minus bare)\n", kGetters[k].first,
                            with - none);
        }
    }
    std::filesystem::remove_all(work_dir());
    benchmark::Shutdown();
    return 0;
}
