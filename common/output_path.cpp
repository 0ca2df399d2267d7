#include "common/output_path.h"

#include "common/error.h"

#include <stdlib.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace fs = std::filesystem;

namespace l2d {
namespace {

/// The path as the file system will resolve it: absolute, `..` and symlinks of existing parts resolved.
fs::path resolved(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    return ec ? fs::absolute(path).lexically_normal() : p;
}

/// Throws InputError("<option>: cannot write in folder <dir>: <errno text>") unless a file can be
/// created there (a probe made and removed at once; access() would pass root anywhere, e.g. /proc).
void check_writable_folder(const std::string& option, const fs::path& dir) {
    std::string probe = (dir / ".l2d-probe-XXXXXX").string();
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) throw InputError(option + ": cannot write in folder " + dir.string() + ": " + std::strerror(errno));
    ::close(fd);
    ::unlink(probe.c_str());
}

bool inside(const fs::path& path, const fs::path& dir) {
    const fs::path rel = path.lexically_relative(dir);
    return !rel.empty() && *rel.begin() != ".." && rel != ".";
}

}  // namespace

void check_output_files(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs,
                        const NamedPath& own_dir) {
    const fs::path own = own_dir.path.empty() ? fs::path() : resolved(own_dir.path);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        const auto& [option, path] = outputs[i];
        if (path.empty()) throw InputError(option + ": empty path");
        std::error_code ec;
        const fs::file_status st = fs::status(path, ec);  // follows a symlink: its target is what is replaced
        if (fs::exists(st) && !fs::is_regular_file(st))
            throw InputError(option + ": " + path + " exists and is not a regular file" +
                             (fs::is_directory(st) ? " (a folder)" : ""));
        const fs::path target = resolved(path);
        if (!fs::is_directory(target.parent_path(), ec))
            throw InputError(option + ": folder " + fs::path(path).parent_path().string() + " does not exist");
        check_writable_folder(option, target.parent_path());
        if (!own.empty() && (inside(target, own) || target == own))
            throw InputError(option + ": " + path + " is inside " + own_dir.option + " " + own_dir.path +
                             " (the command's own outputs go there)");
        for (std::size_t k = 0; k < i; ++k)
            if (resolved(outputs[k].path) == target)
                throw InputError(option + ": " + path + " is also " + outputs[k].option);
        for (const auto& in : inputs)
            if (!in.path.empty() && resolved(in.path) == target)
                throw InputError(option + ": " + path + " is an input (" + in.option + ") and would be overwritten");
    }
}

}  // namespace l2d
