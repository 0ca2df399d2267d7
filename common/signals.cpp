#include "common/signals.h"

#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace l2d {
namespace {

volatile sig_atomic_t g_signal = 0;

// A plain function of internal linkage: an extern "C" one here kept external linkage despite the
// anonymous namespace, so the library exported `on_interrupt` and a consumer's function of that
// name took its place (a break-it review; test style.exported_symbols).
void on_interrupt(int sig) {
    if (g_signal == 0) g_signal = sig;
}

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

std::mutex g_mutex;
int g_depth = 0;
struct sigaction g_previous[3];

}  // namespace

int interrupt_signal() { return g_signal; }

std::string signal_name(int sig) {
    switch (sig) {
        case SIGINT: return "SIGINT";
        case SIGTERM: return "SIGTERM";
        case SIGHUP: return "SIGHUP";
        // A child's death (tools/sweep/sweep_runner.cpp says how a point's run ended).
        case SIGKILL: return "SIGKILL";
        case SIGSEGV: return "SIGSEGV";
        case SIGABRT: return "SIGABRT";
        case SIGBUS: return "SIGBUS";
        case SIGFPE: return "SIGFPE";
        case SIGILL: return "SIGILL";
        default: return "signal " + std::to_string(sig);
    }
}

void throw_if_interrupted() {
    if (const int sig = g_signal) throw Interrupted(sig);
}

InterruptScope::InterruptScope() {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (g_depth++ > 0) return;
    struct sigaction sa {};
    sa.sa_handler = on_interrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &sa, &g_previous[i]);
}

InterruptScope::~InterruptScope() {
    std::lock_guard<std::mutex> lock(g_mutex);
    if (--g_depth > 0) return;
    for (int i = 0; i < 3; ++i) sigaction(kSignals[i], &g_previous[i], nullptr);
    g_signal = 0;  // the interrupt was the outermost scope's (signals.h)
}

TempPath::~TempPath() {
    if (path_.empty()) return;
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

std::filesystem::path temp_folder() {
    const char* env = std::getenv("TMPDIR");
    const std::filesystem::path folder = env != nullptr && *env != '\0' ? env : "/tmp";
    std::error_code ec;
    if (!std::filesystem::is_directory(folder, ec))
        throw InputError(std::string(env != nullptr && *env != '\0' ? "TMPDIR=" : "") + folder.string() +
                         ": not a folder (temporary files go there; set TMPDIR to a writable folder)");
    return folder;
}

std::filesystem::path make_temp_dir(const std::filesystem::path& parent, const std::string& prefix) {
    std::string tmpl = (parent / (prefix + "XXXXXX")).string();
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data()))
        throw OutputError(parent.string() + ": cannot create a temporary directory: " + std::strerror(errno));
    return std::filesystem::path(buf.data());
}

std::filesystem::path make_scratch_dir(const std::filesystem::path& parent, const std::string& prefix) {
    namespace fs = std::filesystem;
    std::error_code ec;
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        const std::string rest = name.substr(prefix.size());
        const auto dash = rest.find('-');
        if (dash == 0 || dash == std::string::npos || rest.find_first_not_of("0123456789") != dash) continue;
        const long pid = std::strtol(rest.substr(0, dash).c_str(), nullptr, 10);
        struct stat st {};
        if (pid <= 0 || pid == static_cast<long>(::getpid()) || ::lstat(it->path().c_str(), &st) != 0 ||
            !S_ISDIR(st.st_mode) || st.st_uid != ::geteuid())
            continue;
        if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask)
        std::error_code rm;
        fs::remove_all(it->path(), rm);  // best effort: another run may be removing it too
    }
    return make_temp_dir(parent, prefix + std::to_string(::getpid()) + "-");
}

std::string short_host_name() {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0) buf[0] = '\0';
    std::string h = buf;
    for (char& c : h)
        if (c == '-' || c == '.') c = '_';  // '-' separates the fields of a work folder's name
    return h.empty() ? "host" : h;
}

}  // namespace l2d
