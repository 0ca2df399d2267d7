// Helpers of the data tests: paths of the shipped files and small files written by the tests.
#pragma once

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>
#include <vector>

namespace l2d::data::test {

inline std::string openacc_file(const std::string& part) {
    return std::string(L2D_SOURCE_DIR) + "/data/openacc-zalazone/handling_" + part + ".csv";
}

/// Folder of the shipped CIRCLES I-24 drives (data/circles-i24-train/).
inline std::string circles_dir() { return std::string(L2D_SOURCE_DIR) + "/data/circles-i24-train"; }

/// Every shipped CIRCLES drive (file names end in .csv and contain "_masterArray_"), sorted.
inline std::vector<std::string> circles_files() {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(circles_dir())) {
        const std::string name = e.path().filename().string();
        if (name.find("_masterArray_") != std::string::npos && e.path().extension() == ".csv")
            out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// The test process's own temp folder, removed when the process ends (ctest runs the tests as
/// separate processes, possibly at the same time; each left its folder behind before: hundreds of
/// l2d_data_tests-<pid> in /tmp after a few test runs).
class TempFolder {
public:
    TempFolder() : dir_(std::filesystem::temp_directory_path() / ("l2d_data_tests-" + std::to_string(::getpid()))) {
        std::filesystem::create_directories(dir_);
    }
    ~TempFolder() {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;
    const std::filesystem::path& path() const { return dir_; }

private:
    std::filesystem::path dir_;
};

/// Writes `content` to a fresh file in the test's temp folder and returns its path.
inline std::string write_temp(const std::string& name, const std::string& content) {
    static const TempFolder folder;
    const auto path = (folder.path() / name).string();
    std::ofstream(path, std::ios::trunc) << content;
    return path;
}

}  // namespace l2d::data::test
