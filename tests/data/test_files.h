// Helpers of the data tests: paths of the shipped files and small files written by the tests.
#pragma once

#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <string>

namespace l2d::data::test {

inline std::string openacc_file(const std::string& part) {
    return std::string(L2D_SOURCE_DIR) + "/data/openacc-zalazone/handling_" + part + ".csv";
}

/// Writes `content` to a fresh file in the test's temp folder and returns its path.
inline std::string write_temp(const std::string& name, const std::string& content) {
    // Per process: ctest runs the tests as separate processes, possibly at the same time.
    const auto dir = std::filesystem::temp_directory_path() / ("l2d_data_tests-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto path = (dir / name).string();
    std::ofstream(path, std::ios::trunc) << content;
    return path;
}

}  // namespace l2d::data::test
