// data/lead_profiles/README.md names only files that exist, and names every profile there: each
// file name in it (x.csv, x.md, x.py, with or without a path) is found beside the README, at the
// repository root or in a directory the README names (`../openacc-zalazone/`), and every .csv
// in the folder is named. Each measured profile has the provenance sidecar the README promises
// (the synthetic one has none), and no sidecar is left without its profile.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {
namespace fs = std::filesystem;

const fs::path kDir = fs::path(L2D_SOURCE_DIR) / "data" / "lead_profiles";

std::string readme() {
    std::ifstream in(kDir / "README.md");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// File names in `text`: runs of name characters ending in a known extension, not part of a
/// pattern such as `<file>.provenance.md` or `circles_<split>_<drive>.csv`.
std::set<std::string> named_files(const std::string& text) {
    static const std::regex name(R"((^|[^A-Za-z0-9_./<>-])([A-Za-z0-9_./-]+\.(csv|md|py|sh|json))\b)");
    std::set<std::string> out;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), name); it != std::sregex_iterator(); ++it) {
        const std::string n = (*it)[2];
        if (n[0] == '.' && n.rfind("../", 0) != 0) continue;  // ".provenance.md" of a pattern
        out.insert(n);
    }
    return out;
}

std::vector<fs::path> search_dirs(const std::string& text) {
    std::vector<fs::path> dirs{kDir, fs::path(L2D_SOURCE_DIR)};
    static const std::regex dir_name(R"(`(\.\./[A-Za-z0-9_./-]+/)`)");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), dir_name); it != std::sregex_iterator(); ++it)
        dirs.push_back(kDir / (*it)[1].str());
    return dirs;
}

TEST(LeadProfilesReadme, EveryNamedFileExists) {
    const std::string text = readme();
    ASSERT_FALSE(text.empty());
    const auto dirs = search_dirs(text);
    const auto names = named_files(text);
    EXPECT_GE(names.size(), 11u) << "the 11 profiles at least";
    for (const auto& n : names) {
        bool found = false;
        for (const auto& d : dirs) found = found || fs::exists(d / n);
        EXPECT_TRUE(found) << "data/lead_profiles/README.md names " << n << ", which is not in data/lead_profiles/, "
                           << "the repository root or a directory the README names";
    }
}

TEST(LeadProfilesReadme, EveryProfileIsNamed) {
    const auto names = named_files(readme());
    int profiles = 0;
    for (const auto& e : fs::directory_iterator(kDir)) {
        if (e.path().extension() != ".csv") continue;
        ++profiles;
        EXPECT_TRUE(names.count(e.path().filename().string())) << e.path().filename() << " is not named in the README";
    }
    EXPECT_GE(profiles, 11);
}

TEST(LeadProfilesReadme, MeasuredProfilesHaveTheirSidecars) {
    for (const auto& e : fs::directory_iterator(kDir)) {
        const std::string f = e.path().filename().string();
        if (e.path().extension() == ".csv" && f != "synthetic_smooth.csv") {
            EXPECT_TRUE(fs::exists(kDir / (f + ".provenance.md"))) << f;
        }
        const std::string sidecar = ".provenance.md";
        if (f.size() > sidecar.size() && f.compare(f.size() - sidecar.size(), sidecar.size(), sidecar) == 0) {
            EXPECT_TRUE(fs::exists(kDir / f.substr(0, f.size() - sidecar.size()))) << f << " has no profile";
        }
    }
}

}  // namespace
