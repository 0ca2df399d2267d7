// CIRCLES I-24 loader (tools/data/circles_loader.h) on the 28 shipped drives and on small
// hand-made files: units, radar target switches, missing RelativeVelocity, malformed input.
// Also checks data/circles-i24-train/split.csv (every drive once, a session never across splits).
#include "tests/data/test_files.h"
#include "tools/data/circles_loader.h"
#include "tools/data/csv_fields.h"
#include "tools/data/data_error.h"
#include "tools/data/following_record.h"
#include "tools/data/load_dataset.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace l2d::data {
namespace {

using test::circles_dir;
using test::circles_files;
using test::write_temp;

/// Raw columns of one shipped file, parsed here independently of the loader.
struct RawDrive {
    std::vector<double> t_s, velocity, gap, rel, lat, lon;
};

RawDrive read_raw(const std::string& path) {
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    if (!line.empty() && line.back() == '\r') line.pop_back();  // the files have CRLF line ends
    EXPECT_EQ(line, "Time,Velocity,Acceleration,SpaceGap,RelativeVelocity,LatitudeGPS,LongitudeGPS");
    RawDrive d;
    const double nan = std::nan("");
    while (std::getline(in, line)) {
        const auto f = split_csv_line(line);
        const auto cell = [&](std::size_t c) { return parse_cell(f[c], path, 0, "x").value_or(nan); };
        d.t_s.push_back(cell(0));
        d.velocity.push_back(cell(1));
        d.gap.push_back(cell(3));
        d.rel.push_back(cell(4));
        d.lat.push_back(cell(5));
        d.lon.push_back(cell(6));
    }
    return d;
}

double haversine_m(double lat1, double lon1, double lat2, double lon2) {
    const double r = 6371000.0, rad = M_PI / 180.0;
    const double dlat = (lat2 - lat1) * rad, dlon = (lon2 - lon1) * rad;
    const double h = std::sin(dlat / 2) * std::sin(dlat / 2) +
                     std::cos(lat1 * rad) * std::cos(lat2 * rad) * std::sin(dlon / 2) * std::sin(dlon / 2);
    return 2.0 * r * std::asin(std::sqrt(h));
}

double median(std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x[x.size() / 2];
}

TEST(CirclesUnits, VelocityIsKmhAndRelativeVelocityIsLeaderMinusEgo) {
    const auto files = circles_files();
    ASSERT_EQ(files.size(), 28u);
    double ratio_min = 1e9, ratio_max = 0.0;
    std::vector<double> medians;
    for (const auto& path : files) {
        const RawDrive d = read_raw(path);
        double integral_m = 0.0, gps_m = 0.0;
        for (std::size_t i = 1; i < d.t_s.size(); ++i) {
            integral_m += 0.5 * (d.velocity[i - 1] + d.velocity[i]) / 3.6 * (d.t_s[i] - d.t_s[i - 1]);
            gps_m += haversine_m(d.lat[i - 1], d.lon[i - 1], d.lat[i], d.lon[i]);
        }
        const double ratio = integral_m / gps_m;
        ratio_min = std::min(ratio_min, ratio);
        ratio_max = std::max(ratio_max, ratio);
        EXPECT_NEAR(ratio, 1.0, 0.03) << path;  // km/h; m/s would give 3.6, mph 1.6
        std::vector<double> v;
        for (double x : d.velocity) v.push_back(x / 3.6);
        medians.push_back(median(v));
        EXPECT_GT(medians.back(), 5.0) << path;
        EXPECT_LT(medians.back(), 36.0) << path;
        EXPECT_GT(gps_m, 12500.0) << path;  // the same 13.1 km stretch
        EXPECT_LT(gps_m, 13800.0) << path;
    }
    std::cout << "integral of Velocity/3.6 / GPS path length: " << ratio_min << " .. " << ratio_max
              << "; median speeds " << *std::min_element(medians.begin(), medians.end()) << " .. "
              << *std::max_element(medians.begin(), medians.end()) << " m/s\n";
    EXPECT_GT(median(medians), 20.0);  // freeway
    EXPECT_LT(median(medians), 33.0);
}

TEST(CirclesUnits, GapDerivativeFollowsRelativeVelocityInSign) {
    // d SpaceGap/dt against RelativeVelocity on hole-free stretches of one dense-traffic drive:
    // positively correlated, so RelativeVelocity is leader minus ego (ego minus leader would
    // give a negative correlation).
    const Dataset data = load_dataset(circles_dir() + "/2021-03-15-12-46-38_masterArray_0_8314.csv");
    const RawDrive raw = read_raw(data.source_path);
    double sxy = 0, sxx = 0, syy = 0, sx = 0, sy = 0;
    std::size_t n = 0;
    for (const auto& seg : data.at(kCirclesEgoId).segments) {
        if (seg.leader_id.empty() || seg.size() < 50) continue;
        for (std::size_t i = 5; i + 5 < seg.size(); ++i) {
            const double dgap = (seg.gap_m[i + 5] - seg.gap_m[i - 5]) / (10 * seg.dt_s);
            const auto k = static_cast<std::size_t>(std::llround((seg.time_s[i] - raw.t_s[0]) / 0.1));
            const double rv = raw.rel[k];
            sx += dgap, sy += rv, sxx += dgap * dgap, syy += rv * rv, sxy += dgap * rv, ++n;
        }
    }
    ASSERT_GT(n, 1000u);
    const double cov = sxy / n - sx / n * sy / n;
    const double corr = cov / std::sqrt((sxx / n - sx / n * sx / n) * (syy / n - sy / n * sy / n));
    std::cout << "correlation of d gap/dt with RelativeVelocity: " << corr << " over " << n << " samples\n";
    EXPECT_GT(corr, 0.3);
}

TEST(CirclesLoader, EveryShippedDriveLoadsWithContinuousEgoSpeed) {
    std::size_t with_records = 0;
    for (const auto& path : circles_files()) {
        const Dataset d = load_dataset(path);
        EXPECT_EQ(d.format, "circles");
        EXPECT_NEAR(d.dt_s, 0.1, 1e-6);
        const RawDrive raw = read_raw(path);
        EXPECT_EQ(d.data_rows, raw.t_s.size());
        const auto& ego = d.at(kCirclesEgoId);
        // Leader changes split the ego's segments but keep nearly all of its speed samples.
        EXPECT_GT(static_cast<double>(ego.sample_count()), 0.98 * raw.t_s.size()) << path;
        for (const auto& seg : ego.segments) {
            const auto k = static_cast<std::size_t>(std::llround((seg.time_s[0] - raw.t_s[0]) / 0.1));
            EXPECT_NEAR(seg.speed_mps[0], raw.velocity[k] / 3.6, 1e-12);
            if (seg.leader_id.empty()) continue;
            // A following segment never holds a target switch, and its leader speed is ego + RelativeVelocity.
            for (std::size_t i = 1; i < seg.size(); ++i)
                ASSERT_LE(std::abs(seg.gap_m[i] - seg.gap_m[i - 1]), kTargetSwitchJump_m) << path << " " << seg.time_s[i];
            for (std::size_t i = 0; i < seg.size(); ++i) ASSERT_LE(seg.gap_m[i], kMaxRadarGap_m);
            const auto& leader = d.at(seg.leader_id);
            if (!leader.segments.empty() && std::isfinite(raw.rel[k]) && leader.segments[0].time_s[0] == seg.time_s[0]) {
                EXPECT_NEAR(leader.segments[0].speed_mps[0], raw.velocity[k] / 3.6 + raw.rel[k], 1e-9);
            }
        }
        const auto records = following_records(d, kCirclesEgoId, -1e300, 1e300);
        const bool has_rel = std::any_of(raw.rel.begin(), raw.rel.end(), [](double x) { return std::isfinite(x); });
        if (has_rel) {
            EXPECT_GT(sample_count(records), raw.t_s.size() / 2) << path;
            ++with_records;
        } else {
            EXPECT_TRUE(records.empty()) << path;  // no leader speed: no car-following records
        }
    }
    EXPECT_EQ(with_records, 26u);  // session 2021-03-31 has no RelativeVelocity
}

const char* kHeader = "Time,Velocity,Acceleration,SpaceGap,RelativeVelocity,LatitudeGPS,LongitudeGPS\n";

std::string row(double t, const std::string& v_kmh, const std::string& gap, const std::string& rel) {
    std::ostringstream r;
    r.precision(15);
    r << t << ',' << v_kmh << ",0," << gap << ',' << rel << ",36.0,-86.6\n";
    return r.str();
}

/// 20 s at 10 Hz, ego 72 km/h (20 m/s), leader 1 m/s faster so the gap grows 0.1 m per sample.
/// Target switch at sample 80 (gap jumps 10 m), no target (252) at 120-129, a 2-sample
/// RelativeVelocity hole at 40-41 (bridged) and a 10-sample one at 150-159 (cuts the records).
std::string synthetic_drive() {
    std::string text = kHeader;
    for (int i = 0; i < 200; ++i) {
        double gap = 30.0 + 0.1 * i - (i >= 80 ? 10.0 : 0.0);
        std::string g = std::to_string(gap);
        if (i >= 120 && i < 130) g = "252";
        const bool rel_missing = (i >= 40 && i < 42) || (i >= 150 && i < 160);
        text += row(1.6e9 + 0.1 * i, "72", g, rel_missing ? "" : "1.0");
    }
    return text;
}

TEST(CirclesLoader, TargetSwitchAndNoTargetStartNewLeaders) {
    const Dataset d = load_dataset(write_temp("circles_ok.csv", synthetic_drive()));
    EXPECT_EQ(d.format, "circles");
    const auto& ego = d.at(kCirclesEgoId);
    // Segments: radar1 [0, 79], jump sample 80 without leader, radar2 [81, 119], no target
    // [120, 129], radar3 [130, 199]. The 1-sample no-leader segment is dropped (< 3 samples).
    std::vector<std::string> leaders;
    for (const auto& s : ego.segments) leaders.push_back(s.leader_id);
    EXPECT_EQ(leaders, (std::vector<std::string>{"radar1", "radar2", "", "radar3"}));
    ASSERT_EQ(ego.segments.size(), 4u);
    EXPECT_EQ(ego.segments[0].size(), 80u);
    EXPECT_EQ(ego.segments[1].size(), 39u);
    EXPECT_EQ(ego.segments[2].size(), 10u);
    EXPECT_TRUE(std::isnan(ego.segments[2].gap_m[0]));
    EXPECT_NEAR(ego.segments[0].speed_mps[5], 20.0, 1e-12);
    EXPECT_NEAR(ego.segments[1].gap_m[0], 30.0 + 8.1 - 10.0, 1e-9);
    // Leaders: ego speed + RelativeVelocity; the 2-sample hole is bridged, the 10-sample one splits.
    const auto& r1 = d.at("radar1");
    ASSERT_EQ(r1.segments.size(), 1u);
    EXPECT_EQ(r1.segments[0].interpolated_samples, 2u);
    EXPECT_NEAR(r1.segments[0].speed_mps[41], 21.0, 1e-12);
    EXPECT_EQ(d.at("radar3").segments.size(), 2u);
    // Records: radar1 7.9 s; radar2 3.8 s and radar3 1.9 s + 3.9 s are shorter than 5 s (dropped).
    const auto records = following_records(d, kCirclesEgoId, -1e300, 1e300);
    ASSERT_EQ(records.size(), 1u);
    EXPECT_EQ(records[0].size(), 80u);
    EXPECT_NEAR(records[0].leader_speed_mps[10], 21.0, 1e-12);
}

void expect_error(const std::string& name, const std::string& text, const std::string& where, const std::string& what) {
    const std::string path = write_temp(name, text);
    try {
        load_dataset(path, "circles");
        ADD_FAILURE() << name << ": no DataError";
    } catch (const DataError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path + ":" + where), std::string::npos) << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << msg;
    }
}

TEST(CirclesLoader, MalformedFilesNameFileLineAndProblem) {
    std::string ok = kHeader;  // data lines 2-6
    for (int i = 0; i < 5; ++i) ok += row(100 + 0.1 * i, "50", "20", "0.5");
    expect_error("circles_no_column.csv", "Time,Velocity,SpaceGap\n1,2,3\n", "1:", "no column 'RelativeVelocity'");
    expect_error("circles_cells.csv", ok + "100.5,50\n", "7:", "expected 7 cells, got 2");
    expect_error("circles_nan_speed.csv", ok + row(100.5, "fast", "20", "0.5"), "7:",
                 "column 'Velocity': not a number 'fast'");
    expect_error("circles_no_time.csv", ok + row(100.5, "50", "20", "0.5").replace(0, 5, ""), "7:",
                 "column 'Time': missing value");
    expect_error("circles_backwards.csv", ok + row(100.3, "50", "20", "0.5"), "7:", "does not increase");
    expect_error("circles_off_grid.csv", ok + row(100.55, "50", "20", "0.5"), "7:", "off the");
    expect_error("circles_negative_speed.csv", ok + row(100.5, "-3", "20", "0.5"), "7:", "negative speed");
    expect_error("circles_negative_gap.csv", ok + row(100.5, "50", "-1", "0.5"), "7:", "negative gap");
    expect_error("circles_one_row.csv", std::string(kHeader) + row(1, "50", "20", "0.5"), "2:", "fewer than 2 data rows");
}

TEST(CirclesSplit, EveryDriveOnceAndNoSessionAcrossSplits) {
    std::ifstream in(circles_dir() + "/split.csv");
    ASSERT_TRUE(in);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "file,session,split");
    std::set<std::string> listed;
    std::map<std::string, std::string> split_of_session;
    std::map<std::string, std::set<std::string>> sessions_of_split;
    while (std::getline(in, line)) {
        const auto f = split_csv_line(line);
        ASSERT_EQ(f.size(), 3u) << line;
        const std::string file(f[0]), session(f[1]), split(f[2]);
        EXPECT_TRUE(listed.insert(file).second) << "listed twice: " << file;
        EXPECT_EQ(file.substr(0, file.find("_masterArray_")), session) << file;
        EXPECT_TRUE(split == "train" || split == "validation" || split == "test") << line;
        const auto [it, fresh] = split_of_session.emplace(session, split);
        EXPECT_EQ(it->second, split) << "session " << session << " is in two splits";
        sessions_of_split[split].insert(session);
    }
    std::set<std::string> shipped;
    for (const auto& p : circles_files()) shipped.insert(std::filesystem::path(p).filename().string());
    EXPECT_EQ(listed, shipped);
    EXPECT_EQ(sessions_of_split["train"].size(), 10u);
    EXPECT_EQ(sessions_of_split["validation"].size(), 2u);
    EXPECT_EQ(sessions_of_split["test"].size(), 2u);
}

}  // namespace
}  // namespace l2d::data
