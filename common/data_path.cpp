#include "common/data_path.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

namespace l2d {
namespace {
namespace fs = std::filesystem;

constexpr const char* kNotFound = "<learn2drive data not found: set L2D_DATA_DIR>";
constexpr const char* kBuildTreeFile = "learn2drive-data-dir";
constexpr int kParentLevels = 3;

/// Where the image holding this function was loaded from (a shared library, a Python module or
/// the executable itself).
fs::path this_image_dir() {
    Dl_info info{};
    if (dladdr(reinterpret_cast<const void*>(&this_image_dir), &info) == 0 || info.dli_fname == nullptr) return {};
    std::error_code ec;
    const fs::path p = fs::canonical(info.dli_fname, ec);
    return ec ? fs::path() : p.parent_path();
}

fs::path exe_dir() {
    std::error_code ec;
    const fs::path p = fs::canonical("/proc/self/exe", ec);
    return ec ? fs::path() : p.parent_path();
}

struct Located {
    fs::path data;     ///< the data folder
    fs::path scripts;  ///< the plotting scripts' folder
};

/// Rule 2 of the header: an installed prefix or a build tree near this image or the executable.
std::optional<Located> locate_near_binaries() {
    for (const fs::path& start : {this_image_dir(), exe_dir()}) {
        if (start.empty()) continue;
        fs::path dir = start;
        for (int level = 0; level <= kParentLevels; ++level, dir = dir.parent_path()) {
            std::error_code ec;
            const fs::path share = dir / "share" / "learn2drive";
            if (fs::is_directory(share, ec)) return Located{share, share / "plot"};
            std::ifstream marker(dir / kBuildTreeFile);
            std::string line;
            if (marker && std::getline(marker, line) && !line.empty()) {
                const fs::path data = line;
                return Located{data, data.parent_path() / "tools" / "plot"};
            }
            if (!dir.has_relative_path()) break;  // reached "/"
        }
    }
    return std::nullopt;
}

}  // namespace

std::optional<std::string> find_data_dir() {
    const char* env = std::getenv("L2D_DATA_DIR");
    if (env != nullptr && *env != '\0') return std::string(env);
    if (auto found = locate_near_binaries()) return found->data.string();
    return std::nullopt;
}

std::string data_path(const std::string& relative) {
    return find_data_dir().value_or(kNotFound) + "/" + relative;
}

std::string plot_script_path(const std::string& name) {
    const auto found = locate_near_binaries();
    // Without a data folder, the place the script would have in it (plot/, as installed).
    return (found ? found->scripts.string() : std::string(kNotFound) + "/plot") + "/" + name;
}

}  // namespace l2d
