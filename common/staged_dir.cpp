#include "common/staged_dir.h"

#include "common/checksum.h"
#include "common/error.h"

#include <fcntl.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <filesystem>
#include <vector>

namespace l2d {
namespace fs = std::filesystem;
namespace {

const char* const kRecord = "manifest.json";

std::string errno_text() { return std::strerror(errno); }

void fsync_dir(const std::string& dir) {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
    if (fd < 0) return;
    ::fsync(fd);
    ::close(fd);
}

/// Whether every entry of `dir` has a namesake among the staged outputs: then `dir` holds nothing
/// but an earlier run's outputs that the new ones replace, and may be swapped out whole.
bool replaced_whole(const fs::path& dir, const fs::path& staging) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (!fs::exists(staging / e.path().filename(), ec)) return false;
    return !ec;
}

}  // namespace

StagedDir::StagedDir(std::string dir, std::string option) : dir_(std::move(dir)), option_(std::move(option)) {
    if (dir_.empty()) throw InputError(option_ + ": empty path");
    fs::path target = fs::absolute(fs::path(dir_)).lexically_normal();
    if (target.filename().empty()) target = target.parent_path();
    // A symbolic link in DIR's path is followed: `--out out` with out -> /bigdisk/x writes
    // /bigdisk/x, and its lock is that folder's (a break-it review: the link was replaced by a
    // folder, the results landed on the wrong disk, and a second run through another link to a
    // busy folder was not refused).
    {
        std::error_code wc;
        const fs::path real = fs::weakly_canonical(target, wc);
        if (!wc && !real.empty()) target = real;
    }
    const fs::path parent = target.parent_path();
    const std::string name = target.filename().string();
    std::error_code ec;
    if (fs::exists(target, ec) && !fs::is_directory(target, ec))
        throw OutputError(option_ + ": " + dir_ + " exists and is not a directory");
    // The folders above DIR this creates, removed again (when empty) if nothing is committed.
    for (fs::path p = parent; !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
        created_parents_.push_back(p.string());
        if (p == p.parent_path()) break;
    }
    fs::create_directories(parent, ec);
    if (ec) throw OutputError(option_ + ": cannot create " + parent.string() + ": " + ec.message());
    if (::access(parent.c_str(), W_OK) != 0) throw OutputError(option_ + ": cannot write in " + parent.string() + ": " + errno_text());
    // A folder holding files of the user's is filled, not replaced: its lock and staging folder
    // live inside it (a sweep discards a killed point's folder whole, leftovers included).
    merge_ = fs::is_directory(target, ec) && !fs::is_empty(target, ec) && !fs::exists(target / kRecord, ec);
    const fs::path home = merge_ ? target : parent;
    // A long DIR name is cut to 180 bytes plus its hash in the lock's and staging folder's names: a
    // legal 240-byte --out name made "File name too long" with ".staging-XXXXXX" added (NAME_MAX 255).
    const std::string short_name = name.size() <= 200 ? name : name.substr(0, 180) + "-" + fnv1a64_hex(name);
    const std::string base = merge_ ? ".l2d-run" : "." + short_name;
    lock_ = FileLock::try_take((home / (base + ".lock")).string(), option_ + ": cannot write in " + parent.string() + ": ");
    if (!lock_) throw InputError(option_ + ": " + dir_ + " is busy (another run is writing it)");
    const std::string prefix = base + ".staging-";
    for (const auto& e : fs::directory_iterator(home, ec))
        if (e.path().filename().string().rfind(prefix, 0) == 0) fs::remove_all(e.path(), ec);  // left by a killed run
    std::string tmpl = (home / (prefix + "XXXXXX")).string();
    if (::mkdtemp(tmpl.data()) == nullptr) {
        const std::string why = errno_text();
        lock_.reset();
        throw OutputError(option_ + ": cannot create a folder in " + parent.string() + ": " + why);
    }
    // mkdtemp makes it 0700; DIR gets the mode a plain mkdir would give it (0777 less the umask),
    // so that a group or a cluster's other users read the results as they read any folder.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::chmod(tmpl.c_str(), 0777 & ~mask);
    staging_ = tmpl;
    dir_ = target.string();
}

StagedDir::~StagedDir() {
    std::error_code ec;
    if (!committed_ && !staging_.empty()) fs::remove_all(staging_, ec);
    lock_.reset();  // before the folders above DIR: the lock file may be in the deepest of them
    // Deepest first; a folder another run has put something in meanwhile is not empty and stays.
    if (!committed_)
        for (const auto& p : created_parents_)
            if (!fs::remove(p, ec)) break;
}

void StagedDir::commit() {
    fsync_dir(staging_);
    std::error_code ec;
    if (merge_ || (fs::exists(dir_, ec) && !replaced_whole(dir_, staging_))) {
        // A folder of the user's (e.g. a sweep point's, with its point.cfg and log, or an earlier
        // run's outputs beside the user's own files): move the outputs in one by one, the completion
        // record manifest.json last. An earlier record goes first, so that until the new one lands
        // the folder reads as incomplete rather than as the earlier run with some new files.
        if (!merge_ && ::unlink((fs::path(dir_) / kRecord).c_str()) != 0 && errno != ENOENT)
            throw OutputError(option_ + ": cannot replace " + (fs::path(dir_) / kRecord).string() + ": " + errno_text());
        std::vector<fs::path> entries;
        for (const auto& e : fs::directory_iterator(staging_, ec)) entries.push_back(e.path());
        std::stable_partition(entries.begin(), entries.end(), [](const fs::path& p) { return p.filename() != kRecord; });
        for (const auto& from : entries) {
            const fs::path to = fs::path(dir_) / from.filename();
            if (fs::is_directory(to, ec)) fs::remove_all(to, ec);
            if (::rename(from.c_str(), to.c_str()) != 0)
                throw OutputError(option_ + ": cannot move " + from.filename().string() + " into " + dir_ + ": " + errno_text());
        }
        fs::remove_all(staging_, ec);
    } else if (!fs::exists(dir_, ec)) {
        if (::rename(staging_.c_str(), dir_.c_str()) != 0)
            throw OutputError(option_ + ": cannot move the outputs into " + dir_ + ": " + errno_text());
    } else {
        if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) != 0)
            throw OutputError(option_ + ": cannot replace " + dir_ + ": " + errno_text());
        fs::remove_all(staging_, ec);  // now the earlier set
    }
    committed_ = true;
    fsync_dir(fs::path(dir_).parent_path().string());
}

}  // namespace l2d
