#include "tools/learn2drive/plot_tool.h"

#include "common/data_path.h"
#include "common/error.h"
#include "common/format.h"
#include "tools/sweep/sweep_runner.h"

#include <cstdlib>
#include <filesystem>
#include <optional>

namespace fs = std::filesystem;

namespace l2d::cli {

std::string plot_script() {
    if (const char* env = std::getenv("L2D_PLOT_SCRIPT"); env && *env) {
        if (!fs::is_regular_file(env)) throw InputError(std::string("L2D_PLOT_SCRIPT: no such file ") + env);
        return env;
    }
    const fs::path script = plot_script_path("l2d_plot.py");  // installed or build tree (common/data_path.h)
    if (!fs::is_regular_file(script))
        throw InternalError("the plotting tool is missing: " + script.string() + " (set L2D_PLOT_SCRIPT to its path)");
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
