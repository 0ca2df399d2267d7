#include "tools/sweep/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <sstream>

namespace l2d::sweep {
namespace fs = std::filesystem;

void write_file_atomically(const fs::path& path, const std::string& content) {
    // The temporary name carries the pid so concurrent writers (job-array tasks) never share one.
    const fs::path tmp = path.string() + ".tmp-" + std::to_string(getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out || !(out << content) || !out.flush()) {
            std::error_code ec;
            fs::remove(tmp, ec);
            throw SweepIoError("cannot write " + tmp.string());
        }
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw SweepIoError("cannot rename " + tmp.string() + " to " + path.string() + ": " + ec.message());
    }
}

std::string read_whole_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SweepIoError("cannot read " + path.string());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace l2d::sweep
