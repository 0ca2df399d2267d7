// Where the commands find the plotting tool, tools/plot/l2d_plot.py (Debian's python3 with
// matplotlib runs it). No source-tree path is compiled in: common/data_path.h's
// plot_script_path() finds it relative to the binary (an install's share/learn2drive/plot/, or
// the build tree's record of the sources). The environment variable L2D_PLOT_SCRIPT, when set,
// names the script instead.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace l2d::cli {

/// The folder of figures a command draws from its tables (reproduce's plots/, platoon-benchmark's
/// timespace/), kept in step with them. A break-it review found a rerun with other options (or one
/// interrupted while plotting, or given --no-plots) left the earlier run's figures beside the new
/// tables: 7 of 8 plots of another controller, diagrams of a drive no longer in the benchmark.
/// - remove_recorded(): when the tables are rewritten, the figures the last drawing recorded in
///   DIR/.figures go, and so does the record; files of the user's stay.
/// - stage(): the plotter draws into a fresh DIR/../.NAME.staging-HOST-PID-XXXXXX
///   (common/signals.h make_scratch_dir: one a killed command of this host left is removed then),
///   so an interrupted or failed drawing leaves no half-written file in DIR.
/// - commit(): the staged files are recorded, then moved into DIR (replacing namesakes); without
///   it, the destructor removes the staging folder.
class FigureFolder {
public:
    explicit FigureFolder(std::filesystem::path dir);
    ~FigureFolder();
    FigureFolder(const FigureFolder&) = delete;
    FigureFolder& operator=(const FigureFolder&) = delete;

    const std::filesystem::path& dir() const { return dir_; }
    void remove_recorded() const;
    /// The staging folder, made on the first call. Throws OutputError.
    const std::filesystem::path& stage();
    /// Throws OutputError.
    void commit();

private:
    std::filesystem::path dir_, staging_;
    bool committed_ = false;
};

/// The script's path; throws InternalError naming the path looked at when it is not there.
std::string plot_script();

/// {python3, script, args...}: the argv that runs the tool with `args`.
std::vector<std::string> plot_command(const std::vector<std::string>& args);

/// Checks, before any work, the plot options a command passes on to the tool as --format and
/// --dpi: the format png, svg or pdf, the resolution a number in [10, 1200] dots per inch (the
/// tool's own rules). Throws InputError naming the option.
void check_plot_options(const std::string& format, const std::string& dpi, const std::string& format_option,
                        const std::string& dpi_option);

}  // namespace l2d::cli
