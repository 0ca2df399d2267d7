#include "tests/sweep/sweep_test_util.h"

#include "tests/bridge/test_util.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

extern char** environ;

namespace l2d::sweep_test {
namespace fs = std::filesystem;

std::vector<std::string> finished_points(const fs::path& sweep_dir) {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(sweep_dir / "points", ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(".tmp-", 0) != 0) out.push_back(name);
    }
    return out;
}

std::vector<std::string> temp_dirs(const fs::path& sweep_dir) {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(sweep_dir / "points", ec)) {
        const std::string name = e.path().filename().string();
        if (name.rfind(".tmp-", 0) == 0) out.push_back(name);
    }
    return out;
}

int processes_mentioning(const std::string& text) {
    int n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc", ec)) {
        const std::string pid = e.path().filename().string();
        if (pid.find_first_not_of("0123456789") != std::string::npos || pid == std::to_string(getpid())) continue;
        std::string cmd = l2d::test::read_file(e.path() / "cmdline");
        for (char& c : cmd)
            if (c == '\0') c = ' ';
        // A zombie has an empty cmdline; only live processes count.
        if (cmd.find(text) != std::string::npos) ++n;
    }
    return n;
}

std::string small_grid(int phis, int seeds, double duration_s) {
    std::ostringstream g;
    g << "# sweep test grid\n"
         "engine = euler\n"
         "lead-profile = " L2D_SOURCE_DIR "/data/lead_profiles/synthetic_smooth.csv\n"
         "duration = "
      << duration_s << "\ncontroller = lstm\nvehicles = 5, 6\nphi = 0:pi/2:" << phis << "\nseed = 1.." << seeds << "\n";
    return g.str();
}

}  // namespace l2d::sweep_test
