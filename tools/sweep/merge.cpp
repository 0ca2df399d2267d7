#include "tools/sweep/merge.h"

#include "common/atomic_file.h"
#include "tools/sweep/point_id.h"
#include "tools/sweep/point_store.h"

#include <algorithm>
#include <map>
#include <optional>
#include <set>

namespace l2d::sweep {
namespace fs = std::filesystem;

namespace {
std::string manifest_outcome(const fs::path& manifest) {
    const std::string text = try_read_whole_file(manifest).value_or("");
    const std::string key = "\"outcome\": \"";
    const auto pos = text.find(key);
    if (pos == std::string::npos) return "";
    const auto end = text.find('"', pos + key.size());
    return text.substr(pos + key.size(), end - pos - key.size());
}
/// The existing table at `path` when it has a row of one of `points` (its point_id column), else
/// nullopt (no file, an unreadable one, or rows of other points only).
std::optional<CsvTable> rows_of_points(const fs::path& path, const std::vector<Point>& points) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return std::nullopt;
    CsvTable table;
    try {
        table = read_csv(path);
    } catch (const std::exception&) {
        return std::nullopt;
    }
    const auto column = std::find(table.header.begin(), table.header.end(), "point_id");
    if (column == table.header.end()) return std::nullopt;
    const auto k = static_cast<std::size_t>(column - table.header.begin());
    std::set<std::string> ids;
    for (const auto& p : points) ids.insert(point_id(p));
    for (const auto& row : table.rows)
        if (k < row.size() && ids.count(row[k])) return table;
    return std::nullopt;
}

/// Whether `merged` would lose something `old` (a results.csv) has: a row of one of `points` whose
/// point_id `merged` has not (drops_rows), a column it has not, or a row of those points that it
/// has otherwise (a user's annotated cell, a result from before a re-run: a break-it review's
/// annotated table was replaced with no copy kept).
bool loses_content(const CsvTable& old, const CsvTable& merged, const std::vector<Point>& points);

/// Whether `old` (a results.csv) has a row of one of `points` whose point_id `merged` has not.
bool drops_rows(const CsvTable& old, const CsvTable& merged, const std::vector<Point>& points) {
    const auto id_column = [](const CsvTable& t) {
        return static_cast<std::size_t>(std::find(t.header.begin(), t.header.end(), "point_id") - t.header.begin());
    };
    std::set<std::string> grid, now;
    for (const auto& p : points) grid.insert(point_id(p));
    const std::size_t k_new = id_column(merged), k_old = id_column(old);
    for (const auto& row : merged.rows)
        if (k_new < row.size()) now.insert(row[k_new]);
    for (const auto& row : old.rows)
        if (k_old < row.size() && grid.count(row[k_old]) && !now.count(row[k_old])) return true;
    return false;
}

bool loses_content(const CsvTable& old, const CsvTable& merged, const std::vector<Point>& points) {
    if (drops_rows(old, merged, points)) return true;
    // A column of the old table's that the new one lacks (one the new table adds loses nothing:
    // the new rows are compared in the old table's columns).
    std::vector<std::size_t> in_new;
    for (const auto& name : old.header) {
        const auto at = std::find(merged.header.begin(), merged.header.end(), name);
        if (!merged.header.empty() && at == merged.header.end()) return true;
        in_new.push_back(static_cast<std::size_t>(at - merged.header.begin()));
    }
    const auto id = std::find(old.header.begin(), old.header.end(), "point_id");
    const auto k = static_cast<std::size_t>(id - old.header.begin());
    std::set<std::string> grid;
    for (const auto& p : points) grid.insert(point_id(p));
    std::set<std::vector<std::string>> now;
    for (const auto& row : merged.rows) {
        std::vector<std::string> projected;
        for (const std::size_t c : in_new) projected.push_back(c < row.size() ? row[c] : std::string());
        now.insert(std::move(projected));
    }
    for (const auto& row : old.rows)
        if (k < row.size() && grid.count(row[k]) && !now.count(row)) return true;
    return false;
}

}  // namespace

CsvTable merged_table(const std::vector<Point>& points, const std::vector<std::string>& names,
                      const fs::path& out_dir, MergeReport* report, const std::string& file,
                      const SharedRunSources& source) {
    CsvTable merged;
    MergeReport local;
    std::vector<std::string> summary_header;
    InputHashCache inputs;  // a point whose input changed since it ran is left out, as a failed check
    std::vector<std::string> unreadable;  // ... and one whose input cannot be read here refuses the merge
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string id = point_id(points[i]);
        const fs::path dir = out_dir / "points" / id;
        std::error_code ec;
        if (!fs::is_directory(dir, ec)) {
            local.missing.push_back(i);
            continue;
        }
        // As a resume says it (sweep_runner.cpp), which then runs the point: its folder's files are
        // another point's run, whose point.cfg passes the check of the folder it resolves to.
        if (fs::is_symlink(dir, ec) && !(i < source.size() && source[i])) {
            local.failed_check.emplace_back(i, "its folder is a link to another point's run (" + fs::read_symlink(dir, ec).string() +
                                                   "), but a run of its own in this grid");
            continue;
        }
        const PointProblem problem = finished_point_problem(dir, points[i], inputs);
        if (problem.input_unreadable) {
            unreadable.emplace_back("point " + std::to_string(i) + " (" + id + "): " + problem.text);
            continue;
        }
        if (!problem.text.empty()) {
            local.failed_check.emplace_back(i, problem.text);
            continue;
        }
        const CsvTable summary = read_csv(dir / file);
        if (summary_header.empty()) {
            summary_header = summary.header;
            merged.header = {"point", "point_id"};
            // A repeated option (grid.h) gets one column per line: name, name.2, name.3, ...
            std::map<std::string, int> seen;
            for (const auto& name : names) {
                const int n = ++seen[name];
                merged.header.push_back(n == 1 ? name : name + "." + std::to_string(n));
            }
            merged.header.push_back("outcome");
            merged.header.insert(merged.header.end(), summary_header.begin(), summary_header.end());
        } else if (summary.header != summary_header) {
            throw InputError((dir / file).string() + ": columns differ from the other points'");
        }
        const std::string outcome = manifest_outcome(dir / "manifest.json");
        for (const auto& row : summary.rows) {
            std::vector<std::string> out = {std::to_string(i), id};
            std::map<std::string, int> occurrence;
            for (const auto& name : names) {
                const std::string* v = points[i].find(name, occurrence[name]++);
                out.push_back(v ? *v : "");
            }
            out.push_back(outcome);
            out.insert(out.end(), row.begin(), row.end());
            merged.rows.push_back(std::move(out));
        }
        ++local.merged;
    }
    if (!unreadable.empty()) throw InputError(refusal_for_unreadable_input(unreadable.front(), unreadable.size(), out_dir));
    if (report) *report = local;
    return merged;
}

MergeReport merge_results(const std::vector<Point>& points, const std::vector<std::string>& names,
                          const fs::path& out_dir, const SharedRunSources& source) {
    MergeReport report;
    const CsvTable table = merged_table(points, names, out_dir, &report, "summary.csv", source);
    std::string text = table.header.empty() ? "point,point_id\n" : csv_line(table.header);
    const fs::path results = out_dir / "results.csv";
    const std::optional<CsvTable> old = rows_of_points(results, points);
    if (report.merged == 0 && !points.empty()) {
        // None of these points is finished. A results.csv of another grid's sweep in DIR stays as
        // it was (a merge with the wrong grid replaced it by a header-only table); one that holds
        // rows of these points is out of date (a break-it review: their inputs had changed, the
        // re-run failed, and the old rows stayed) and keeps its header without rows.
        if (!old) return report;
        text = csv_line(old->header);
    }
    // Rows of points the new table lacks (their folders deleted to free disk, or failing their
    // check) were the only copy of those results (a break-it review: a merge after `rm -rf
    // points/*` emptied results.csv): the earlier table is kept whole as results.old.csv; so is
    // one with a column or a row the new table has otherwise (loses_content).
    if (old && loses_content(*old, table, points)) {
        const std::optional<std::string> before = try_read_whole_file(results);
        if (before) {
            // A new name each time: a second merge that dropped rows again replaced the first
            // copy, and the rows only it had were lost (a review of the change).
            report.kept_old = out_dir / "results.old.csv";
            std::error_code ec;
            for (int k = 2; fs::exists(report.kept_old, ec); ++k) report.kept_old = out_dir / ("results.old." + std::to_string(k) + ".csv");
            write_file_atomically(report.kept_old, *before);
        }
    }
    for (const auto& row : table.rows) text += csv_line(row);
    write_file_atomically(results, text);
    report.written = true;
    return report;
}

}  // namespace l2d::sweep
