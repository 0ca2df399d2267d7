#include "tests/data/test_files.h"
#include "tools/data/ared_loader.h"
#include "tools/data/data_error.h"
#include "tools/data/following_record.h"
#include "tools/data/load_dataset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace l2d::data {
namespace {

using test::write_temp;

const char* kHeader =
    "exp_id,veh_id,length,height,make,year,model,timestamp,cam_distance,cam_velocity,cam_acceleration,leader_id,"
    "cam_leader_gap,follower_id,cam_follower_gap,obd_velocity,obd_fuel_rate,cam_upper_front_x,cam_upper_front_y,"
    "cam_lower_rear_x,cam_lower_rear_y\n";

std::string row(int veh, double t, const std::string& speed, const std::string& leader, const std::string& gap) {
    std::ostringstream r;
    r.precision(15);
    r << "A," << veh << ",4.5,1.5,make,2010,model," << t << ",0," << speed << ",nan," << leader << "," << gap
      << ",nan,nan,nan,nan,nan,nan,nan,nan\n";
    return r.str();
}

/// Three vehicles at 30 Hz for 3 s, rows interleaved by time (long format). Vehicle 2 misses one
/// sample (bridged) and vehicle 3 misses 15 (0.5 s, a split); leader 1 <- 2 <- 3, vehicle 1's
/// leader is unknown (nan).
std::string ring_file() {
    std::string text = kHeader;
    for (int i = 0; i < 90; ++i) {
        const double t = 1000.0 + i / 30.0;
        text += row(1, t, std::to_string(8.0 + 0.01 * i), "nan", "nan");
        text += row(2, t, i == 40 ? "nan" : std::to_string(7.5), "1", std::to_string(10.0 + 0.005 * i));
        text += row(3, t, (i >= 50 && i < 65) ? "nan" : std::to_string(7.0), "2.0", std::to_string(12.0));
    }
    return text;
}

TEST(AredLoader, LongFormatWithNanHolesAndLeaders) {
    const Dataset d = load_dataset(write_temp("ared_ok.csv", ring_file()));
    EXPECT_EQ(d.format, "ared");
    EXPECT_EQ(d.data_rows, 270u);
    EXPECT_NEAR(d.dt_s, 1.0 / 30.0, 1e-9);
    ASSERT_EQ(d.vehicles.size(), 3u);
    const auto& v1 = d.at("1");
    ASSERT_EQ(v1.segments.size(), 1u);
    EXPECT_TRUE(v1.segments[0].leader_id.empty());
    EXPECT_NEAR(v1.segments[0].accel_mps2[45], 0.3, 1e-9);  // 0.01 m/s per 1/30 s
    const auto& v2 = d.at("2");
    ASSERT_EQ(v2.segments.size(), 1u);
    EXPECT_EQ(v2.segments[0].interpolated_samples, 1u);
    EXPECT_EQ(v2.segments[0].leader_id, "1");
    EXPECT_NEAR(v2.segments[0].gap_m[40], 10.2, 1e-9);
    const auto& v3 = d.at("3");
    ASSERT_EQ(v3.segments.size(), 2u);
    EXPECT_EQ(v3.segments[0].leader_id, "2");  // "2.0" normalised
    EXPECT_EQ(v3.segments[0].size(), 50u);
    EXPECT_NEAR(v3.segments[1].t_begin_s(), 1000.0 + 65.0 / 30.0, 1e-9);
    // Records of 3 behind 2: the two segments are shorter than 5 s, so none.
    EXPECT_TRUE(following_records(d, "3", -1e9, 1e9).empty());
}

TEST(AredLoader, UnsortedRowsAreOrderedByTimestamp) {
    std::string text = kHeader;
    for (int i = 29; i >= 0; --i) text += row(7, i / 30.0, std::to_string(i), "nan", "nan");
    const Dataset d = load_ared(write_temp("ared_unsorted.csv", text));
    ASSERT_EQ(d.at("7").segments.size(), 1u);
    EXPECT_DOUBLE_EQ(d.at("7").segments[0].speed_mps[3], 3.0);
    EXPECT_NEAR(d.at("7").segments[0].accel_mps2[10], 30.0, 1e-6);
}

void expect_error(const std::string& name, const std::string& text, const std::string& where, const std::string& what) {
    const std::string path = write_temp(name, text);
    try {
        load_ared(path);
        ADD_FAILURE() << name << ": no DataError";
    } catch (const DataError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path + ":" + where), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
}

TEST(AredLoader, MalformedFilesNameFileLineAndProblem) {
    std::string ok;  // lines 2-6
    for (int i = 0; i < 5; ++i) ok += row(1, i / 30.0, "5", "nan", "nan");
    expect_error("ared_no_column.csv", "veh_id,timestamp,cam_velocity,leader_id\n1,0,5,nan\n", "1:",
                 "no column 'cam_leader_gap'");
    expect_error("ared_bad_speed.csv", kHeader + ok + row(1, 5.0 / 30, "fast", "nan", "nan"), "7:",
                 "column 'cam_velocity': not a number 'fast'");
    expect_error("ared_cells.csv", std::string(kHeader) + ok + "A,1,4.5\n", "7:", "expected 21 cells, got 3");
    expect_error("ared_duplicate.csv", kHeader + ok + row(1, 1.0 / 30, "5", "nan", "nan"), "7:",
                 "second row at timestamp");
    expect_error("ared_off_grid.csv", kHeader + ok + row(1, 6.5 / 30, "5", "nan", "nan"), "7:",
                 "off the");
    expect_error("ared_no_id.csv", kHeader + ok + row(1, 5.0 / 30, "5", "nan", "nan").replace(2, 1, "nan"), "7:",
                 "column 'veh_id': missing value");
}

TEST(LoadDataset, UnknownLayoutIsAnError) {
    const std::string path = write_temp("neither.csv", "a,b,c\n1,2,3\n");
    EXPECT_THROW(load_dataset(path), DataError);
    EXPECT_THROW(load_dataset(path, "xml"), DataError);
}

}  // namespace
}  // namespace l2d::data
