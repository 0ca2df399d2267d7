#include "tests/data/test_files.h"
#include "tools/data/consistency.h"
#include "tools/data/data_error.h"
#include "tools/data/openacc_loader.h"
#include "tools/data/platoon_roles.h"

#include <gtest/gtest.h>

#include <map>

namespace l2d::data {
namespace {

using test::openacc_file;
using test::write_temp;

TEST(OpenAccLoader, RealFilesHaveTheDocumentedRowsAndPlausibleSpeeds) {
    const std::map<std::string, std::size_t> rows = {
        {"part22", 3200}, {"part26", 2761}, {"part35", 3211}, {"part40", 2781}};
    for (const auto& [part, n] : rows) {
        const Dataset d = load_openacc(openacc_file(part));
        EXPECT_EQ(d.data_rows, n) << part;
        EXPECT_NEAR(d.dt_s, 0.1, 1e-9) << part;
        EXPECT_GE(d.vehicles.size(), 7u) << part;
        for (const auto& v : d.vehicles) {
            EXPECT_GT(v.sample_count(), n / 2) << part << " vehicle " << v.vehicle_id;
            for (const auto& s : v.segments) {
                for (std::size_t i = 0; i < s.size(); ++i) {
                    ASSERT_GE(s.speed_mps[i], 0.0) << part << " vehicle " << v.vehicle_id;
                    ASSERT_LE(s.speed_mps[i], 25.0) << part << " vehicle " << v.vehicle_id;
                    ASSERT_LT(std::abs(s.accel_mps2[i]), 8.0) << part << " vehicle " << v.vehicle_id;
                }
            }
        }
    }
}

TEST(OpenAccLoader, IvsOfVehicleKIsTheGapOfVehicleKPlusOne) {
    const Dataset d = load_openacc(openacc_file("part22"));
    EXPECT_TRUE(d.at("2").segments.front().leader_id.empty());  // vehicle 1 has no data
    EXPECT_EQ(d.at("3").segments.front().leader_id, "2");
    EXPECT_EQ(d.at("11").segments.front().leader_id, "10");
    // First data row: IVS2 = 5.364351780581028 is vehicle 3's gap.
    EXPECT_DOUBLE_EQ(d.at("3").segments.front().gap_m.front(), 5.364351780581028);
    EXPECT_EQ(platoon_chain(d, "", 5), (std::vector<std::string>{"2", "3", "4", "5", "6"}));
}

TEST(OpenAccLoader, GapRateMatchesSpeedDifferenceOnTheMainPairs) {
    // Pairs whose gap consistency is high in every file (the pairs used for calibration).
    const std::map<std::string, std::vector<std::string>> followers = {
        {"part22", {"3", "4", "5", "6"}}, {"part26", {"3", "4", "5", "6"}},
        {"part35", {"5", "6", "7", "8"}}, {"part40", {"5", "6"}}};
    for (const auto& [part, ids] : followers) {
        const auto report = consistency_report(load_openacc(openacc_file(part)));
        for (const auto& id : ids) {
            bool found = false;
            for (const auto& p : report) {
                if (p.follower_id != id) continue;
                found = true;
                EXPECT_GT(p.correlation, 0.9) << part << " follower " << id;
                EXPECT_LT(p.rms_mps, 0.5) << part << " follower " << id;
                EXPECT_GT(p.samples, 2500u) << part << " follower " << id;
            }
            EXPECT_TRUE(found) << part << " follower " << id;
        }
    }
}

TEST(OpenAccLoader, LongHolesSplitSegmentsShortOnesAreBridged) {
    const Dataset d = load_openacc(openacc_file("part22"));
    // Vehicle 7 misses runs of 6-8 samples (0.6-0.8 s > 0.3 s): 4 segments.
    EXPECT_EQ(d.at("7").segments.size(), 4u);
    // Vehicle 11 misses single samples and one pair (<= 0.3 s): bridged into one segment.
    ASSERT_EQ(d.at("11").segments.size(), 1u);
    EXPECT_EQ(d.at("11").segments.front().interpolated_samples, 3u);
}

TEST(OpenAccLoader, NegativeSpacingNoiseIsKeptAsMeasured) {
    const Dataset d = load_openacc(openacc_file("part40"));
    double min_gap = 1e9;
    for (const auto& s : d.at("3").segments)
        for (double g : s.gap_m) min_gap = std::min(min_gap, g);
    EXPECT_LT(min_gap, -2.0);
    EXPECT_GT(min_gap, -3.0);
}

const char* kMeta = "Date,9,10,2019\nVehicle_order,A,B,C\nNumber_of_vehicles,3\nACC,0\nDistance_setting,\n";

TEST(OpenAccLoader, SmallFileWithBlankCells) {
    std::string text = std::string(kMeta) + "Time,Speed1,Speed2,IVS1\n";
    for (int i = 0; i < 20; ++i)
        text += std::to_string(100 + 0.1 * i) + ",10," + (i == 7 ? "" : "9") + "," + std::to_string(20 - 0.1 * i) + "\n";
    const Dataset d = load_openacc(write_temp("small_openacc.csv", text));
    EXPECT_EQ(d.data_rows, 20u);
    const auto& v2 = d.at("2");
    ASSERT_EQ(v2.segments.size(), 1u);
    EXPECT_EQ(v2.segments[0].interpolated_samples, 1u);
    EXPECT_DOUBLE_EQ(v2.segments[0].speed_mps[7], 9.0);
    EXPECT_EQ(v2.segments[0].leader_id, "1");
}

void expect_error(const std::string& name, const std::string& text, const std::string& where, const std::string& what) {
    const std::string path = write_temp(name, text);
    try {
        load_openacc(path);
        ADD_FAILURE() << name << ": no DataError";
    } catch (const DataError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path + ":" + where), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
}

TEST(OpenAccLoader, MalformedFilesNameFileLineAndProblem) {
    expect_error("no_meta.csv", "Time,Speed1\n0,1\n", "1:", "expected metadata line 'Date");
    expect_error("bad_header.csv", std::string(kMeta) + "Speed1,Time\n", "6:", "header must start with 'Time'");
    expect_error("bad_cell.csv", std::string(kMeta) + "Time,Speed1\n0,1\n0.1,abc\n", "8:", "column 'Speed1': not a number 'abc'");
    expect_error("short_row.csv", std::string(kMeta) + "Time,Speed1,Speed2\n0,1,1\n0.1,1\n", "8:", "expected 3 cells, got 2");
    expect_error("time_jump.csv", std::string(kMeta) + "Time,Speed1\n0,1\n0.1,1\n0.5,1\n", "9:", "breaks the uniform step");
    expect_error("orphan_ivs.csv", std::string(kMeta) + "Time,Speed1,IVS1\n0,1,5\n", "6:", "'IVS1' has no follower column 'Speed2'");
}

TEST(OpenAccLoader, MissingFile) {
    EXPECT_THROW(load_openacc("/nonexistent/file.csv"), DataError);
}

}  // namespace
}  // namespace l2d::data
