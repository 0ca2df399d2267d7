#include "common/error.h"
#include "bridge/lead_profile.h"
#include "tests/bridge/test_util.h"

#include <gtest/gtest.h>

namespace l2d {
namespace {

using test::fresh_dir;
using test::write_text;

std::string write_profile(const std::string& name, const std::string& text) {
    const auto path = fresh_dir("lead") / name;
    write_text(path, text);
    return path.string();
}

std::string load_error(const std::string& path) {
    try {
        LeadProfile::load(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(LeadProfile, InterpolatesLinearlyAndHoldsTheEnds) {
    const auto path = write_profile("ok.csv", "# comment\nt_s,speed_mps\n10,2\n12,6\n14,6\n");
    const LeadProfile p = LeadProfile::load(path);
    EXPECT_DOUBLE_EQ(p.duration_s(), 4.0);          // the clock starts at the first sample
    EXPECT_DOUBLE_EQ(p.speed_mps(0.0), 2.0);
    EXPECT_DOUBLE_EQ(p.speed_mps(0.5), 3.0);        // 2 + 0.5/2 * (6 - 2)
    EXPECT_DOUBLE_EQ(p.speed_mps(1.0 / 30.0), 2.0 + (1.0 / 30.0) / 2.0 * 4.0);
    EXPECT_DOUBLE_EQ(p.speed_mps(3.0), 6.0);
    EXPECT_DOUBLE_EQ(p.speed_mps(99.0), 6.0);
    EXPECT_DOUBLE_EQ(p.speed_mps(1.0), 4.0);        // going back in time still works
    EXPECT_DOUBLE_EQ(p.distance_m(), 0.5 * (2 + 6) * 2 + 6 * 2);  // 8 + 12 = 20 m
}

TEST(LeadProfile, RejectsBadFilesWithFileAndLine) {
    struct Case {
        const char* name;
        const char* text;
        const char* expect;
    };
    const Case cases[] = {
        {"noheader.csv", "0,1\n1,2\n", "expected header 't_s,speed_mps'"},
        {"text.csv", "t_s,speed_mps\n0,1\n1,fast\n", ":3: column 'speed_mps' is not a number"},
        {"nan.csv", "t_s,speed_mps\n0,1\n1,nan\n", ":3: column 'speed_mps' is not finite"},
        {"order.csv", "t_s,speed_mps\n0,1\n1,2\n1,3\n", ":4: time t_s is not increasing"},
        {"negative.csv", "t_s,speed_mps\n0,1\n1,-0.5\n", ":3: negative speed"},
        {"short.csv", "t_s,speed_mps\n0,1\n1\n", ":3: expected 2 cells, found 1"},
        {"empty.csv", "", "empty file"},
        {"one.csv", "t_s,speed_mps\n0,1\n", "at least two samples"},
    };
    for (const auto& c : cases) {
        const std::string path = write_profile(c.name, c.text);
        const std::string err = load_error(path);
        EXPECT_NE(err.find(path), std::string::npos) << c.name << ": " << err;
        EXPECT_NE(err.find(c.expect), std::string::npos) << c.name << ": " << err;
    }
    EXPECT_NE(load_error("/nonexistent/profile.csv").find("/nonexistent/profile.csv: cannot open"), std::string::npos);
}

}  // namespace
}  // namespace l2d
