// Files a command writes outside its own output folder (run --fcd-output, data lead-profile --out,
// calibrate --out and --table, plot --profiles and --time-space), checked before anything runs:
// each must be a regular file or not exist yet (a device, a FIFO or a folder in its place is
// refused: an atomic rename would replace it), in a folder that exists and takes a new file (a
// probe file is made there and removed at once), and none may be another output of the same
// command, one of its inputs, or lie inside its own output folder.
#pragma once

#include <string>
#include <vector>

namespace l2d {

/// A path given by an option, for messages ("--table").
struct NamedPath {
    std::string option;
    std::string path;
};

/// Throws InputError("<option>: <path> ...") unless every output is a regular file or absent, in
/// an existing folder this process can create files in, no two outputs are the same file, no output is one of `inputs`, and none
/// lies inside `own_dir` (when its path is not empty).
void check_output_files(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs = {},
                        const NamedPath& own_dir = {});

}  // namespace l2d
