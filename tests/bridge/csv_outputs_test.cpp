// Issue 13 F12: in timeseries.csv and summary.csv an empty cell means "no value" (no leader, not
// closing in, no fuel model, not arrived) and a value that is there but not finite is written
// nan / inf, so the two can be told apart.
#include "bridge/summary.h"
#include "bridge/timeseries_writer.h"
#include "common/csv.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

namespace l2d {
namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

VehicleTable two_vehicles() {
    VehicleTable t(2);
    t[0].id = "v1";
    t[0].role = Role::Lead;
    t[1].id = "v2";
    t[1].role = Role::Human;
    t[1].arrive_s = 0.5;
    return t;
}

/// v1: no leader, no fuel value; v2: behind v1 with a NaN gap and an infinite TTC.
std::vector<VehicleSample> one_tick() {
    std::vector<VehicleSample> s(2);
    s[0].slot = 0;
    s[0].state.speed_mps = 10.0;
    s[0].leader_slot = -1;
    s[1].slot = 1;
    s[1].state.speed_mps = 12.0;
    s[1].state.fuel_rate_mgps = kNan;
    s[1].leader_slot = 0;
    s[1].gap_m = kNan;
    s[1].leader_speed_mps = 10.0;
    s[1].time_headway_s = std::nullopt;
    s[1].ttc_s = kInf;
    return s;
}

std::map<std::string, std::map<std::string, std::string>> rows_by_vehicle(const CsvTable& t) {
    std::map<std::string, std::map<std::string, std::string>> out;
    for (const auto& row : t.rows)
        for (std::size_t c = 0; c < t.header.size(); ++c) out[row[t.column("vehicle")]][t.header[c]] = row[c];
    return out;
}

TEST(CsvOutputs, TimeseriesWritesNanAndInfButLeavesNoValueEmpty) {
    const auto dir = test::fresh_dir("csv_outputs_timeseries");
    std::filesystem::create_directories(dir);
    const VehicleTable vehicles = two_vehicles();
    TimeseriesWriter w((dir / "timeseries.csv").string(), vehicles, false);
    const auto tick = one_tick();
    w.record(0.0, tick);
    w.commit();
    const auto rows = rows_by_vehicle(read_csv(dir / "timeseries.csv"));
    const auto& lead = rows.at("v1");
    for (const char* column : {"gap_m", "leader_speed_mps", "time_headway_s", "ttc_s", "fuel_rate_mgps"})
        EXPECT_EQ(lead.at(column), "") << column << ": v1 has no leader and no fuel value";
    const auto& follower = rows.at("v2");
    EXPECT_EQ(follower.at("gap_m"), "nan");
    EXPECT_EQ(follower.at("ttc_s"), "inf");
    EXPECT_EQ(follower.at("fuel_rate_mgps"), "nan");
    EXPECT_EQ(follower.at("time_headway_s"), "");
    EXPECT_EQ(follower.at("leader_speed_mps"), "10");
}

TEST(CsvOutputs, SummaryWritesNanButLeavesNoValueEmpty) {
    const auto dir = test::fresh_dir("csv_outputs_summary");
    std::filesystem::create_directories(dir);
    const VehicleTable vehicles = two_vehicles();
    SummaryAccumulator acc(vehicles, 0.5, true);
    const auto tick = one_tick();
    acc.record(0.0, tick);
    write_summary_csv((dir / "summary.csv").string(), acc.finish({0, 0}, {0, 0}));
    const auto rows = rows_by_vehicle(read_csv(dir / "summary.csv"));
    const auto& lead = rows.at("v1");
    for (const char* column : {"min_gap_m", "mean_time_headway_s", "min_time_headway_s", "min_ttc_s", "arrive_s"})
        EXPECT_EQ(lead.at(column), "") << column;
    EXPECT_EQ(lead.at("total_fuel_g"), "0") << "a fuel model, but no value for v1: nothing added";
    const auto& follower = rows.at("v2");
    EXPECT_EQ(follower.at("min_gap_m"), "nan") << "a NaN gap is not dropped from the minimum";
    EXPECT_EQ(follower.at("min_ttc_s"), "inf");
    EXPECT_EQ(follower.at("total_fuel_g"), "nan");
    EXPECT_EQ(follower.at("mean_time_headway_s"), "");
    EXPECT_EQ(follower.at("arrive_s"), "0.5");
}

TEST(CsvOutputs, SummaryWithoutFuelModelLeavesFuelEmpty) {
    const auto dir = test::fresh_dir("csv_outputs_nofuel");
    std::filesystem::create_directories(dir);
    const VehicleTable vehicles = two_vehicles();
    SummaryAccumulator acc(vehicles, 0.5, false);
    const auto tick = one_tick();
    acc.record(0.0, tick);
    write_summary_csv((dir / "summary.csv").string(), acc.finish({0, 0}, {0, 0}));
    const auto rows = rows_by_vehicle(read_csv(dir / "summary.csv"));
    EXPECT_EQ(rows.at("v1").at("total_fuel_g"), "");
    EXPECT_EQ(rows.at("v2").at("total_fuel_g"), "");
}

}  // namespace
}  // namespace l2d
