#include "tools/sweep/point_store.h"

#include "common/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>

namespace l2d::sweep {
namespace fs = std::filesystem;

namespace {
std::string short_hostname() {
    char buf[256] = {};
    gethostname(buf, sizeof buf - 1);
    std::string h = buf;
    for (char& c : h)
        if (c == '-' || c == '.') c = '_';  // '-' separates the fields of a work directory name
    return h.empty() ? "host" : h;
}
}  // namespace

PointStore::PointStore(fs::path out_dir) : out_dir_(std::move(out_dir)), points_dir_(out_dir_ / "points") {
    std::error_code ec;
    fs::create_directories(points_dir_, ec);
    if (ec) throw OutputError("cannot create " + points_dir_.string() + ": " + ec.message());
    host_ = short_hostname();
}

fs::path PointStore::final_dir(const std::string& id) const { return points_dir_ / id; }

bool PointStore::is_done(const std::string& id) const {
    std::error_code ec;
    return fs::is_directory(final_dir(id), ec);
}

fs::path PointStore::make_temp(const std::string& id) {
    const fs::path p = points_dir_ / (".tmp-" + id + "-" + host_ + "-" + std::to_string(getpid()) + "-" +
                                      std::to_string(counter_++));
    std::error_code ec;
    fs::remove_all(p, ec);
    if (!fs::create_directory(p, ec) || ec)
        throw OutputError("cannot create " + p.string() + (ec ? ": " + ec.message() : ""));
    return p;
}

bool PointStore::commit(const fs::path& temp, const std::string& id) const {
    std::error_code ec;
    fs::rename(temp, final_dir(id), ec);
    if (!ec) return true;
    if (is_done(id)) {  // someone else finished the same point first
        fs::remove_all(temp, ec);
        return false;
    }
    throw OutputError("cannot rename " + temp.string() + " to " + final_dir(id).string() + ": " + ec.message());
}

void PointStore::discard(const fs::path& temp, const std::string& id, bool keep_log) const {
    std::error_code ec;
    if (keep_log && fs::exists(temp / "run.log", ec)) {
        fs::create_directories(out_dir_ / "failed", ec);
        fs::rename(temp / "run.log", out_dir_ / "failed" / (id + ".log"), ec);
    }
    fs::remove_all(temp, ec);
}

void PointStore::remove_stale_temps() const {
    std::error_code ec;
    const std::string prefix = ".tmp-";
    for (const auto& entry : fs::directory_iterator(points_dir_, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind(prefix, 0) != 0) continue;
        // .tmp-<id>-<host>-<pid>-<n>
        const auto p3 = name.rfind('-');
        const auto p2 = p3 == std::string::npos ? std::string::npos : name.rfind('-', p3 - 1);
        const auto p1 = p2 == std::string::npos ? std::string::npos : name.rfind('-', p2 - 1);
        if (p1 == std::string::npos || p1 < prefix.size()) continue;
        const std::string host = name.substr(p1 + 1, p2 - p1 - 1);
        if (host != host_) continue;  // another machine's task may still be running
        long pid = 0;
        try {
            pid = std::stol(name.substr(p2 + 1, p3 - p2 - 1));
        } catch (const std::logic_error&) {
            continue;
        }
        if (pid == getpid()) continue;
        if (pid > 0 && (kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM)) continue;  // still alive
        fs::remove_all(entry.path(), ec);
    }
}

}  // namespace l2d::sweep
