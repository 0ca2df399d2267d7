// The paper-table layout: values per phi and % change against the first phi.
#include "tools/sweep/paper_tables.h"

#include <gtest/gtest.h>

namespace l2d::sweep {
namespace {

CsvTable results() {
    CsvTable t;
    t.header = {"vehicles", "phi", "vehicle", "role", "mean_speed_mps", "energy_indicator_m2ps4", "mean_time_headway_s", "min_gap_m"};
    t.rows = {{"5", "0", "v1", "lead", "10", "0.05", "", ""},       {"5", "0", "v2", "av", "4", "0.02", "2", "5"},
              {"5", "pi/2", "v1", "lead", "10", "0.05", "", ""},    {"5", "pi/2", "v2", "av", "6", "0.55", "1.5", "5.5"},
              {"8", "0", "v1", "lead", "99", "9", "", ""}};
    return t;
}

TEST(PaperTables, ValuesAndChangeAgainstTheFirstPhi) {
    const std::string md = paper_tables_markdown(results(), {"5", {"0", "pi/2"}});
    EXPECT_NE(md.find("#### Mean speed (m/s), 5 vehicles"), std::string::npos) << md;
    EXPECT_NE(md.find("| vehicle | role | phi = 0 | phi = pi/2 | change vs phi = 0 |"), std::string::npos) << md;
    EXPECT_NE(md.find("| v2 | av | 4.00 | 6.00 | +50.00 % |"), std::string::npos) << md;
    EXPECT_NE(md.find("| v2 | av | 0.020 | 0.550 | +2650.00 % |"), std::string::npos) << md;
    EXPECT_NE(md.find("| v2 | av | 2.00 | 1.50 | -25.00 % |"), std::string::npos) << md;
    EXPECT_NE(md.find("| v1 | lead | – | – | n/a |"), std::string::npos) << md;
    EXPECT_EQ(md.find("99"), std::string::npos) << "other platoon sizes are left out";
    const std::string csv = paper_tables_csv(results(), {"5", {"0", "pi/2"}});
    EXPECT_EQ(csv.rfind("metric,vehicle,role,phi=0,phi=pi/2,change_pct_phi=pi/2\n", 0), 0u) << csv;
    EXPECT_NE(csv.find("mean_speed_mps,v2,av,4,6,50.0000\n"), std::string::npos) << csv;
}

TEST(PaperTables, MissingPhiIsAnError) {
    EXPECT_THROW(paper_tables_markdown(results(), {"5", {"0", "pi/4"}}), std::runtime_error);
}

}  // namespace
}  // namespace l2d::sweep
