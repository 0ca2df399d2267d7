#include "tests/fuzz/fuzz_input.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <map>

namespace l2d::fuzz {
namespace {

std::map<std::string, std::string>& scratch_files() {
    static std::map<std::string, std::string> files;
    return files;
}

void remove_scratch_files() {
    for (const auto& [suffix, path] : scratch_files()) std::remove(path.c_str());
}

}  // namespace

std::string input_file(const std::uint8_t* data, std::size_t size, const std::string& suffix) {
    auto& files = scratch_files();
    auto it = files.find(suffix);
    if (it == files.end()) {
        const char* tmp = std::getenv("TMPDIR");
        const std::string dir = tmp && *tmp ? tmp : "/tmp";
        if (files.empty()) std::atexit(remove_scratch_files);
        it = files.emplace(suffix, dir + "/l2d-fuzz-" + std::to_string(::getpid()) + suffix).first;
    }
    std::FILE* f = std::fopen(it->second.c_str(), "wb");
    if (!f) std::abort();  // the harness itself is broken: not a finding in the code under test
    if (size && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    return it->second;
}

}  // namespace l2d::fuzz
