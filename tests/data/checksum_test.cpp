// The shipped OpenACC and CIRCLES files are byte-identical to the published ones (SHA256SUMS next to them,
// whose values match PROVENANCE.md), checked with coreutils sha256sum.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace {

TEST(ShippedData, OpenAccChecksumsMatch) {
    const std::string dir = std::string(L2D_SOURCE_DIR) + "/data/openacc-zalazone";
    std::ifstream sums(dir + "/SHA256SUMS");
    ASSERT_TRUE(sums) << dir << "/SHA256SUMS missing";
    int csv_lines = 0;
    for (std::string line; std::getline(sums, line);)
        if (line.find(".csv") != std::string::npos) ++csv_lines;
    EXPECT_EQ(csv_lines, 4);
    const std::string cmd = "cd '" + dir + "' && sha256sum --quiet --strict -c SHA256SUMS";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

TEST(ShippedData, ProvenanceListsTheSameChecksums) {
    const std::string dir = std::string(L2D_SOURCE_DIR) + "/data/openacc-zalazone";
    std::ifstream prov(dir + "/PROVENANCE.md"), sums(dir + "/SHA256SUMS");
    const std::string provenance((std::istreambuf_iterator<char>(prov)), std::istreambuf_iterator<char>());
    for (std::string line; std::getline(sums, line);) {
        if (line.find(".csv") == std::string::npos) continue;
        EXPECT_NE(provenance.find(line.substr(0, 64)), std::string::npos) << line;
    }
}

TEST(ShippedData, CirclesChecksumsMatch) {
    const std::string dir = std::string(L2D_SOURCE_DIR) + "/data/circles-i24-train";
    std::ifstream sums(dir + "/SHA256SUMS");
    ASSERT_TRUE(sums) << dir << "/SHA256SUMS missing";
    int csv_lines = 0;
    for (std::string line; std::getline(sums, line);)
        if (line.find(".csv") != std::string::npos) ++csv_lines;
    EXPECT_EQ(csv_lines, 28);
    const std::string cmd = "cd '" + dir + "' && sha256sum --quiet --strict -c SHA256SUMS";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

}  // namespace
