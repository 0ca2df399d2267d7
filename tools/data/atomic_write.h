// Writes a whole output file atomically: the content goes to "<path>.<pid>.tmp" in the same
// directory, which is then renamed over `path`, so a reader never sees a half-written file and
// a failed run leaves any previous file intact. Throws DataError naming the path on failure.
#pragma once

#include <string>

namespace l2d::data {

void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace l2d::data
