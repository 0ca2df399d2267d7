#include "tools/learn2drive/plot_tool.h"

#include "common/data_path.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "common/signals.h"
#include "tools/sweep/sweep_runner.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>

namespace fs = std::filesystem;

namespace l2d::cli {

namespace {
constexpr const char* kFigureRecord = ".figures";
}  // namespace

FigureFolder::FigureFolder(fs::path dir) : dir_(std::move(dir)) {}

FigureFolder::~FigureFolder() {
    std::error_code ec;
    if (!staging_.empty() && !committed_) fs::remove_all(staging_, ec);
}

void FigureFolder::remove_recorded() const {
    const std::optional<std::string> record = try_read_whole_file(dir_ / kFigureRecord);
    if (!record) return;
    std::istringstream in(*record);
    std::error_code ec;
    for (std::string name; std::getline(in, name);)
        if (!name.empty() && name.find('/') == std::string::npos && name != "." && name != "..")
            fs::remove(dir_ / name, ec);
    fs::remove(dir_ / kFigureRecord, ec);
}

const fs::path& FigureFolder::stage() {
    if (staging_.empty()) {
        const fs::path parent = dir_.parent_path().empty() ? fs::path(".") : dir_.parent_path();
        // The host in the prefix: a folder another host's command left on a shared filesystem is
        // not judged by this host's pids; one a killed command of this host left goes first.
        staging_ = make_scratch_dir(parent, "." + dir_.filename().string() + ".staging-" + short_host_name() + "-");
    }
    return staging_;
}

void FigureFolder::commit() {
    remove_recorded();  // the earlier drawing's, if the caller has not yet
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw OutputError("cannot create " + dir_.string() + ": " + ec.message());
    std::vector<std::string> names;
    if (!staging_.empty())
        for (const auto& entry : fs::directory_iterator(staging_, ec))
            if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    std::string record;
    for (const std::string& name : names) record += name + "\n";
    // Recorded before they are moved: a command killed in between leaves figures the next one removes.
    write_file_atomically(dir_ / kFigureRecord, record);
    for (const std::string& name : names) {
        fs::rename(staging_ / name, dir_ / name, ec);
        if (ec) throw OutputError("cannot move " + (staging_ / name).string() + " into " + dir_.string() + ": " + ec.message());
    }
    committed_ = true;
    if (!staging_.empty()) fs::remove_all(staging_, ec);
}

std::string plot_script() {
    if (const char* env = std::getenv("L2D_PLOT_SCRIPT"); env && *env) {
        if (!fs::is_regular_file(env)) throw InputError(std::string("L2D_PLOT_SCRIPT: no such file ") + env);
        return env;
    }
    const fs::path script = plot_script_path("l2d_plot.py");  // installed or build tree (common/data_path.h)
    if (!fs::is_regular_file(script))
        // A missing installation, as `run` without its data folder (exit 2, bad input), not a bug.
        throw InputError("the plotting tool is missing: " + script.string() + " (set L2D_PLOT_SCRIPT to its path)");
    return script.string();
}

std::vector<std::string> plot_command(const std::vector<std::string>& args) {
    // Debian's python3 has python3-matplotlib; a python3 earlier on PATH (pyenv) may not.
    std::vector<std::string> argv{L2D_PYTHON, plot_script()};
    argv.insert(argv.end(), args.begin(), args.end());
    return argv;
}

void check_plot_options(const std::string& format, const std::string& dpi, const std::string& format_option,
                        const std::string& dpi_option) {
    if (format != "png" && format != "svg" && format != "pdf")
        throw InputError(format_option + ": expected png, svg or pdf, got '" + format + "'");
    const std::optional<double> x = parse_finite(dpi);
    if (!x || *x < 10 || *x > 1200) throw InputError(dpi_option + ": '" + dpi + "' is not a number in [10, 1200]");
}

}  // namespace l2d::cli
