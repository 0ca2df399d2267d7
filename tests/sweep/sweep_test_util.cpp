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

int Child::wait() {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

Child start_cli(const std::vector<std::string>& args, const fs::path& log_dir) {
    fs::create_directories(log_dir);
    Child c;
    c.out = log_dir / "stdout";
    c.err = log_dir / "stderr";
    std::vector<std::string> argv{L2D_CLI};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargs;
    for (auto& a : argv) cargs.push_back(a.data());
    cargs.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, c.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, c.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&c.pid, cargs[0], &actions, nullptr, cargs.data(), environ) != 0) c.pid = -1;
    posix_spawn_file_actions_destroy(&actions);
    return c;
}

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
      << duration_s << "\nvehicles = 5, 6\nphi = 0:pi/2:" << phis << "\nseed = 1.." << seeds << "\n";
    return g.str();
}

}  // namespace l2d::sweep_test
