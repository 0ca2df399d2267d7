// Throughput of the calibration's grid search: IDM parameter sets evaluated per second
// (items_per_second), each set simulated open loop over the fitted 70 % of data vehicle 4
// (platoon v3) of data/openacc-zalazone/handling_part22.csv at 0.1 s (about 2,240 steps),
// on 1 and 2 std::threads. Target (issue 3): >= 100,000 sets per vehicle in < 60 s on 2 cores,
// i.e. >= 1,667 sets/s.
#include "tools/data/following_record.h"
#include "tools/data/idm_calibration.h"
#include "tools/data/load_dataset.h"

#include <benchmark/benchmark.h>

#include <limits>

namespace {

const std::vector<l2d::data::FollowingRecord>& fit_records() {
    static const auto records = [] {
        const auto data = l2d::data::load_dataset(std::string(L2D_SOURCE_DIR) +
                                                  "/data/openacc-zalazone/handling_part22.csv");
        const double inf = std::numeric_limits<double>::infinity();
        return l2d::data::split_chronologically(l2d::data::following_records(data, "4", -inf, inf), 0.7).first;
    }();
    return records;
}

void BM_GridEvaluation(benchmark::State& state) {
    const auto threads = static_cast<unsigned>(state.range(0));
    // 5^6 = 15,625 sets of the calibration grid per iteration.
    const auto sets = l2d::data::parameter_grid(l2d::data::IdmBounds{}, 5);
    const auto& records = fit_records();
    for (auto _ : state) {
        auto rmse = l2d::data::evaluate_spacing_rmse(sets, records, threads);
        benchmark::DoNotOptimize(rmse.data());
    }
    state.SetItemsProcessed(state.iterations() * static_cast<long long>(sets.size()));
    state.counters["steps_per_set"] = static_cast<double>(l2d::data::sample_count(records));
}
BENCHMARK(BM_GridEvaluation)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
