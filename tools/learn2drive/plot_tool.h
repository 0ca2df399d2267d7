// Where the commands find the plotting tool, tools/plot/l2d_plot.py (Debian's python3 with
// matplotlib runs it). No source-tree path is compiled in: common/data_path.h's
// plot_script_path() finds it relative to the binary (an install's share/learn2drive/plot/, or
// the build tree's record of the sources). The environment variable L2D_PLOT_SCRIPT, when set,
// names the script instead.
#pragma once

#include <string>
#include <vector>

namespace l2d::cli {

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
