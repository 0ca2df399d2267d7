#include "tools/sweep/point_store.h"
#include "tools/sweep/point_id.h"

#include "common/atomic_file.h"
#include "common/checksum.h"
#include "common/format.h"
#include "common/input_file.h"
#include "common/signals.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <sstream>
#include <vector>

namespace l2d::sweep {
namespace fs = std::filesystem;

namespace {
constexpr const char* kRecordMagic = "l2d-point-commit 1";

/// The commit record of the files now in `dir`; throws OutputError when one cannot be read.
std::string commit_record_of(const fs::path& dir) {
    // Every regular file, in the point's subfolders too (a run's network/ and sumo/ outputs: the
    // record covered the top level only, and an edited sumo/tripinfo.xml passed), by its path
    // relative to `dir`.
    std::vector<std::string> names;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const std::string name = fs::relative(it->path(), dir).generic_string();
        if (name == kPointCommitRecord || !fs::is_regular_file(it->symlink_status())) continue;
        names.push_back(name);
    }
    if (ec) throw OutputError("cannot list " + dir.string() + ": " + ec.message());
    std::sort(names.begin(), names.end());
    std::string out = std::string(kRecordMagic) + "\n";
    for (const auto& name : names) {
        std::string line;
        if (!checksum_line_of((dir / name).string(), name, line))
            throw OutputError((dir / name).string() + ": cannot read it to checksum it");
        out += line + "\n";
    }
    return out;
}

}  // namespace

PointStore::PointStore(fs::path out_dir) : out_dir_(std::move(out_dir)), points_dir_(out_dir_ / "points") {
    std::error_code ec;
    fs::create_directories(points_dir_, ec);
    if (ec) throw OutputError("cannot create " + points_dir_.string() + ": " + ec.message());
    host_ = short_host_name();
}

fs::path PointStore::final_dir(const std::string& id) const { return points_dir_ / id; }

bool PointStore::is_done(const std::string& id) const {
    std::error_code ec;
    return fs::is_directory(final_dir(id), ec);
}

bool PointStore::is_link(const std::string& id) const {
    std::error_code ec;
    return fs::is_symlink(final_dir(id), ec);
}

void PointStore::link(const std::string& id, const std::string& source_id) {
    std::error_code ec;
    if (fs::is_directory(final_dir(id), ec) && !is_link(id)) return;  // a run of its own (an earlier sweep's)
    // Named like a work directory, so that remove_stale_temps() removes one a killed sweep left.
    const fs::path temp = temp_name(id);
    fs::remove_all(temp, ec);
    fs::create_directory_symlink(source_id, temp, ec);
    if (!ec) fs::rename(temp, final_dir(id), ec);  // replaces a link, not a directory
    if (ec && !(fs::is_directory(final_dir(id)) && !is_link(id))) {
        std::error_code ignored;
        fs::remove(temp, ignored);
        throw OutputError("cannot link " + final_dir(id).string() + " to " + source_id + ": " + ec.message());
    }
    fs::remove(temp, ec);  // left only when a directory of the point's own was there first
}

fs::path PointStore::temp_name(const std::string& id) {
    return points_dir_ / (".tmp-" + id + "-" + host_ + "-" + std::to_string(getpid()) + "-" + std::to_string(counter_++));
}

fs::path PointStore::make_temp(const std::string& id) {
    const fs::path p = temp_name(id);
    std::error_code ec;
    fs::remove_all(p, ec);
    if (!fs::create_directory(p, ec) || ec)
        throw OutputError("cannot create " + p.string() + (ec ? ": " + ec.message() : ""));
    return p;
}

std::string verify_point_dir(const fs::path& dir) {
    std::string record;
    try {
        record = read_regular_file((dir / kPointCommitRecord).string(), 1 << 20, "commit record");
    } catch (const InputError&) {
        return std::string("no commit record ") + kPointCommitRecord + " (unfinished, edited, or made by an older learn2drive)";
    }
    std::istringstream in(record);
    std::string line;
    if (!std::getline(in, line) || line != kRecordMagic) return std::string(kPointCommitRecord) + ": malformed first line";
    std::size_t files = 0;
    while (std::getline(in, line)) {
        ChecksumLine entry;
        if (!parse_checksum_line(line, entry)) return std::string(kPointCommitRecord) + ": malformed line '" + line + "'";
        // A relative path below the point's folder (no "..", not absolute).
        const fs::path rel(entry.name);
        if (!rel.is_relative() || std::any_of(rel.begin(), rel.end(), [](const fs::path& part) { return part == ".."; }))
            return std::string(kPointCommitRecord) + ": malformed line '" + line + "'";
        const std::string& name = entry.name;
        const std::string& hex = entry.hex;
        const std::uint64_t size = entry.size;
        const fs::path file = dir / name;
        std::error_code ec;
        const auto st = fs::symlink_status(file, ec);
        if (ec || !fs::exists(st)) return name + ": missing (listed in the commit record)";
        if (!fs::is_regular_file(st)) return name + ": no longer a regular file";
        const std::uintmax_t on_disk = fs::file_size(file, ec);
        if (ec || on_disk != size)
            return name + ": size differs from the commit record (" + std::to_string(on_disk) + " bytes, recorded " +
                   std::to_string(size) + ")";
        std::uint64_t hash = 0, actual_size = 0;
        if (!fnv1a64_file(file.string(), hash, actual_size)) return name + ": cannot be read";
        if (hex16(hash) != hex || actual_size != size) return name + ": checksum differs from the commit record";
        ++files;
    }
    if (files == 0) return std::string(kPointCommitRecord) + ": lists no files";
    return "";
}

namespace {

/// One line of a point's inputs.sum: as written, and parsed.
struct RecordedInput {
    std::string line;
    ChecksumLine entry;
};

/// The point's inputs.sum, or "" problem with no entries when it has none (an older learn2drive);
/// a malformed line is the problem.
std::string read_recorded_inputs(const fs::path& dir, std::vector<RecordedInput>& out) {
    std::ifstream in(dir / "inputs.sum");
    std::string line;
    if (!in || !std::getline(in, line) || line != kRunInputsMagic) return "";
    while (std::getline(in, line)) {
        RecordedInput r{line, {}};
        if (!parse_checksum_line(line, r.entry)) return "inputs.sum: malformed line '" + line + "'";
        out.push_back(std::move(r));
    }
    return "";
}

/// The file names among a point's values, as written (a value may list files, a,b, or name one
/// after POS=, as --replay 3=FILE), blanks around each dropped, lexically normal.
std::vector<fs::path> value_files(const Point& point) {
    std::vector<fs::path> out;
    for (const auto& [name, value] : point.settings) {
        std::stringstream items(value);
        std::string item;
        while (std::getline(items, item, ',')) {
            item = item.substr(item.find('=') == std::string::npos ? 0 : item.find('=') + 1);
            item = trimmed(item);
            if (item.empty()) continue;
            const fs::path path = fs::path(item).lexically_normal();
            if (!path.empty()) out.push_back(path);
        }
    }
    return out;
}

/// Which recorded input file changed since the point ran (text "" when none). One that is gone is
/// unreadable (PointProblem) only when the point's own values name it: a file the binary found
/// itself (the shipped lead profile, the LSTM model) is gone after a reinstall into another prefix
/// whose copy a re-run reads (a review of the change: such a resume and merge were refused).
PointProblem inputs_changed(const std::vector<RecordedInput>& recorded, const Point& point, InputHashCache& cache) {
    const fs::path here = fs::current_path();
    const auto named = [&](const std::string& path) {
        for (const fs::path& f : value_files(point))
            if ((f.is_absolute() ? f : (here / f).lexically_normal()).string() == path) return true;
        return false;
    };
    for (const auto& [line, entry] : recorded) {
        auto it = cache.find(entry.name);
        if (it == cache.end()) {
            std::string now;
            checksum_line_of(entry.name, entry.name, now);  // "" when it cannot be read any more
            it = cache.emplace(entry.name, now).first;
        }
        if (it->second != line)
            return {"input " + entry.name + (it->second.empty() ? " is gone" : " changed") + " since the point ran",
                    it->second.empty() && named(entry.name)};
    }
    return {};
}

/// A relative file name among the point's values that resolves, from this invocation's working
/// directory, to another file than the recorded one of that name ("" when none).
PointProblem inputs_moved(const std::vector<RecordedInput>& recorded, const Point& point) {
    const fs::path here = fs::current_path();
    const auto was_read = [&](const std::string& path) {
        return std::any_of(recorded.begin(), recorded.end(), [&](const RecordedInput& r) { return r.entry.name == path; });
    };
    for (const fs::path& relative : value_files(point)) {
        if (relative.is_absolute()) continue;
        const std::string now = (here / relative).lexically_normal().string();
        if (was_read(now)) continue;
        const std::string suffix = "/" + relative.string();
        for (const auto& r : recorded) {
            const std::string& ran = r.entry.name;
            if (ran.size() > suffix.size() && ran.compare(ran.size() - suffix.size(), suffix.size(), suffix) == 0) {
                std::error_code ec;
                if (!fs::is_regular_file(now, ec))
                    return {"input " + relative.string() + " is not found here (" + now + "), the point ran with " + ran, true};
                return {"input " + relative.string() + " is " + now + " here, the point ran with " + ran};
            }
        }
    }
    return {};
}

}  // namespace

/// "" when the point.cfg in `dir` (a link resolved) is of the point its folder is named after;
/// else the problem (a break-it review swapped two points' folders, and both were merged under each
/// other's options).
std::string config_of_another_point(const fs::path& dir) {
    std::error_code ec;
    const fs::path real = fs::canonical(dir, ec);
    std::ifstream in(real / "point.cfg");
    std::string first;
    if (ec || !in || !std::getline(in, first)) return "";  // verify_point_dir names a missing file
    if (first == kPointConfigHeader + real.filename().string()) return "";
    return "point.cfg is not of the point its folder " + real.filename().string() + " is named after (its first line: '" +
           first.substr(0, 80) + "'): the folder was moved or renamed";
}

PointProblem finished_point_problem(const fs::path& dir, const Point& point, InputHashCache& cache) {
    PointProblem problem{verify_point_dir(dir)};
    if (problem.text.empty()) problem.text = config_of_another_point(dir);
    std::vector<RecordedInput> recorded;  // inputs.sum, read once for both checks
    if (problem.text.empty()) problem.text = read_recorded_inputs(dir, recorded);
    if (problem.text.empty()) problem = inputs_changed(recorded, point, cache);
    if (problem.text.empty()) problem = inputs_moved(recorded, point);
    return problem;
}

std::string refusal_for_unreadable_input(const std::string& first, std::size_t count, const fs::path& out_dir) {
    return first + (count > 1 ? " (and " + std::to_string(count - 1) + " more point(s) so)" : std::string()) +
           "; the finished result" + (count > 1 ? "s are" : " is") + " kept and nothing was changed: run from the folder " +
           "the sweep ran in, or restore the file, or remove the point's folder in " + (out_dir / "points").string() +
           " to run it anew";
}

void PointStore::remove_finished(const std::string& id) const {
    const fs::path aside = points_dir_ / (".tmp-bad-" + id + "-" + host_ + "-" + std::to_string(getpid()) + "-" +
                                          std::to_string(counter_));
    std::error_code ec;
    fs::rename(final_dir(id), aside, ec);
    if (ec) throw OutputError("cannot move " + final_dir(id).string() + " aside to re-run it: " + ec.message());
    fs::remove_all(aside, ec);
}

bool PointStore::commit(const fs::path& temp, const std::string& id) const {
    write_file_atomically(temp / kPointCommitRecord, commit_record_of(temp));
    std::error_code ec;
    fs::rename(temp, final_dir(id), ec);
    if (!ec) {
        // A failure record of an earlier attempt is out of date now (a break-it review found
        // failed/<id>.log beside the finished point); failed/ goes when it is empty.
        fs::remove(out_dir_ / "failed" / (id + ".log"), ec);
        fs::remove(failed_config(id), ec);
        fs::remove(out_dir_ / "failed", ec);
        return true;
    }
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
        if (fs::exists(temp / "point.cfg", ec)) fs::rename(temp / "point.cfg", failed_config(id), ec);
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
