// SummaryAccumulator's metrics window (run --metrics-from): hand-fed ticks, hand-computed figures.
#include "bridge/metrics.h"
#include "bridge/summary.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>
#include <sstream>

namespace l2d {
namespace {

namespace fs = std::filesystem;

VehicleSample sample(std::size_t slot, double speed_mps, double accel_mps2, double gap_m) {
    VehicleSample s{};
    s.slot = slot;
    s.state.speed_mps = speed_mps;
    s.state.accel_mps2 = accel_mps2;
    s.state.fuel_rate_mgps = 1000.0;  // 1 g/s
    s.leader_slot = -1;
    s.gap_m = gap_m;
    s.leader_speed_mps = std::nullopt;  // no value: the figures below have none either
    s.time_headway_s = std::nullopt;
    s.ttc_s = std::nullopt;
    return s;
}

// dt = 1 s, window from 10 s, ticks t = 0..20:
//   v1 departs at 0 and leaves after t = 4 (speed 10, gap 1 m): no tick in the window;
//   v2 is there throughout, speed = t, accel 1, gap 50 - t: the window holds t = 10..20;
//   v3 departs at 15, speed 7, accel -2, gap 30: counted from its departure.
class SummaryWindow : public ::testing::Test {
protected:
    void SetUp() override {
        table_ = {{"v1", "", Role::Lead, 5.0, 0.0, 4.0, ""}, {"v2", "", Role::Av, 5.0, 0.0, std::nullopt, ""}, {"v3", "", Role::Human, 5.0, 15.0, std::nullopt, ""}};
        SummaryAccumulator acc(table_, 1.0, true, 10.0);
        for (int t = 0; t <= 20; ++t) {
            std::vector<VehicleSample> samples;
            if (t <= 4) samples.push_back(sample(0, 10.0, 0.5, 1.0));
            samples.push_back(sample(1, t, 1.0, 50.0 - t));
            if (t >= 15) samples.push_back(sample(2, 7.0, -2.0, 30.0));
            acc.record(static_cast<double>(t), samples);
        }
        rows_ = acc.finish({3, 2, 0}, {1, 0, 0});
    }
    VehicleTable table_;
    std::vector<VehicleSummary> rows_;
};

TEST_F(SummaryWindow, AVehicleGoneBeforeTheWindowHasNoFiguresButKeepsItsCollisions) {
    const VehicleSummary& v1 = rows_.at(0);
    EXPECT_FALSE(v1.measured);
    EXPECT_TRUE(std::isnan(v1.mean_speed_mps));
    EXPECT_TRUE(std::isnan(v1.speed_std_mps));
    EXPECT_TRUE(std::isnan(v1.energy_indicator));
    EXPECT_FALSE(v1.min_gap_m.has_value()) << "its 1 m gap was in the warm-up";
    EXPECT_FALSE(v1.total_fuel_g.has_value());
    EXPECT_EQ(v1.time_in_network_s, 0.0);
    EXPECT_EQ(v1.collisions, 1) << "collisions count over the whole run";
}

TEST_F(SummaryWindow, AVehiclePresentThroughoutIsCountedFromTheWindowsStart) {
    const VehicleSummary& v2 = rows_.at(1);
    EXPECT_TRUE(v2.measured);
    EXPECT_DOUBLE_EQ(v2.mean_speed_mps, 15.0);                // mean of 10..20
    EXPECT_DOUBLE_EQ(v2.speed_std_mps, std::sqrt(10.0));      // population std of 11 consecutive integers
    EXPECT_DOUBLE_EQ(v2.energy_indicator, 0.5);
    EXPECT_DOUBLE_EQ(v2.min_gap_m.value(), 30.0);                     // 50 - 20
    EXPECT_DOUBLE_EQ(v2.total_fuel_g.value(), 11.0);                  // 11 ticks of 1 g/s x 1 s
    EXPECT_DOUBLE_EQ(v2.time_in_network_s, 10.0) << "t = 10..20, there at the end: 10 s, not 11 ticks";
    EXPECT_EQ(v2.interventions, 2) << "the loop's count within the window, passed through";
}

TEST_F(SummaryWindow, AVehicleDepartingAfterTheStartIsCountedFromItsDeparture) {
    const VehicleSummary& v3 = rows_.at(2);
    EXPECT_DOUBLE_EQ(v3.mean_speed_mps, 7.0);
    EXPECT_DOUBLE_EQ(v3.energy_indicator, 2.0);
    EXPECT_DOUBLE_EQ(v3.time_in_network_s, 5.0);  // t = 15..20, there at the end
    EXPECT_DOUBLE_EQ(v3.depart_s, 15.0);
}

TEST_F(SummaryWindow, CsvLeavesTheFiguresOfAnUnmeasuredVehicleEmpty) {
    const fs::path path = test::fresh_dir("summary-window") / "summary.csv";
    fs::create_directories(path.parent_path());
    write_summary_csv(path.string(), rows_);
    std::istringstream in(test::read_file(path));
    std::string header, v1;
    std::getline(in, header);
    std::getline(in, v1);
    // vehicle, role, then 8 figures and the interventions empty, collisions 1, depart 0, arrive 4,
    // and no time in the window (a break-it review saw 0 there, where README says empty).
    EXPECT_EQ(v1, "v1,lead,,,,,,,,,,1,0,4,");
}

TEST(SummaryWindowEdge, WindowFromZeroCountsEveryTick) {
    const VehicleTable table{{"v1", "", Role::Human, 5.0, 0.0, std::nullopt, ""}};
    SummaryAccumulator acc(table, 0.5, false, 0.0);
    for (int k = 0; k < 4; ++k) {
        const VehicleSample s = sample(0, 2.0 * k, 0.0, 10.0);
        acc.record(0.5 * k, {&s, 1});
    }
    const auto rows = acc.finish({0}, {0});
    EXPECT_DOUBLE_EQ(rows[0].mean_speed_mps, 3.0);  // (0 + 2 + 4 + 6) / 4
    EXPECT_DOUBLE_EQ(rows[0].time_in_network_s, 1.5) << "t = 0..1.5, there at the end";
}

TEST(SummaryWindowEdge, TickAHairBelowTheStartCountsAsInTheWindow) {
    // The Euler clock k dt can land 1e-15 s below the requested start; such a tick is the start.
    EXPECT_TRUE(in_metrics_window(20.0 - 1e-12, 20.0));
    EXPECT_FALSE(in_metrics_window(20.0 - 1e-3, 20.0));
}

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

// SUMO 1.15's getLeader gives -DBL_MAX for a vehicle standing in the way inside a junction (a QA
// grid: summary.csv had min_gap_m -1.8e308, a time headway of -inf). derive_samples makes it a gap
// of 0 m (headway 0, no TTC); an ordinary gap passes unchanged.
TEST(DeriveSamples, SumosInTheWayGapIsZeroForTheFigures) {
    std::vector<RoadVehicle> road(3);
    for (std::size_t i = 0; i < road.size(); ++i) {
        road[i].slot = i;
        road[i].state.speed_mps = 10.0;
    }
    road[1].leader_slot = 0;
    road[1].gap_m = -std::numeric_limits<double>::max();
    road[2].leader_slot = 1;
    road[2].gap_m = 25.0;
    const std::vector<long long> position_of_slot{0, 1, 2};
    std::vector<VehicleSample> samples;
    derive_samples(road, position_of_slot, samples);
    ASSERT_EQ(samples.size(), 3u);
    ASSERT_TRUE(samples[1].gap_m.has_value());
    EXPECT_EQ(*samples[1].gap_m, 0.0);
    ASSERT_TRUE(samples[1].time_headway_s.has_value());
    EXPECT_EQ(*samples[1].time_headway_s, 0.0);
    EXPECT_FALSE(samples[1].ttc_s.has_value());
    EXPECT_EQ(*samples[2].gap_m, 25.0);
    EXPECT_DOUBLE_EQ(*samples[2].time_headway_s, 2.5);
    EXPECT_FALSE(samples[0].gap_m.has_value()) << "no leader";
}

}  // namespace
}  // namespace l2d

namespace l2d {
namespace {

// A break-it review: a 400-byte vehicle id overran the console table's line buffer, its figures
// were lost and the next row's id was glued on. Each row is now one line, whatever the id.
// The console table cut std::to_string's text at 8 characters: -83.46578751913069 read -83.4657
// and 163.24418760 read 163.2441 (27 of 100 cells off in a break-it review), and 123456789 would
// have read 12345678. It rounds to 7 significant digits now.
TEST(SummaryTable, FiguresAreRoundedNotCut) {
    VehicleSummary v;
    v.id = "f.0";
    v.min_gap_m = -83.46578751913069;
    v.total_fuel_g = 163.24418760;
    v.mean_time_headway_s = 123456789.0;
    const std::string table = format_summary_table({v});
    EXPECT_NE(table.find("-83.46579"), std::string::npos) << table;
    EXPECT_NE(table.find("163.2442"), std::string::npos) << table;
    EXPECT_NE(table.find("1.234568e+08"), std::string::npos) << table;
}

TEST(SummaryTable, ALongIdKeepsItsRowAndTheNextRowStartsALine) {
    VehicleSummary long_id, short_id;
    long_id.id = std::string(400, 'x');
    long_id.mean_speed_mps = 12.5;
    long_id.collisions = 7;
    short_id.id = "v2";
    short_id.mean_speed_mps = 3.25;
    const std::string table = format_summary_table({long_id, short_id});
    std::istringstream lines(table);
    std::string header, first, second, extra;
    ASSERT_TRUE(std::getline(lines, header));
    ASSERT_TRUE(std::getline(lines, first));
    ASSERT_TRUE(std::getline(lines, second));
    EXPECT_FALSE(std::getline(lines, extra)) << table;
    EXPECT_EQ(first.rfind(long_id.id + " human", 0), 0u) << first;
    EXPECT_NE(first.find("12.500"), std::string::npos) << first;
    EXPECT_EQ(first.back(), '7') << first;
    EXPECT_EQ(second.rfind("v2       human", 0), 0u) << second;
    EXPECT_NE(second.find("3.250"), std::string::npos) << second;
}

}  // namespace
}  // namespace l2d
