#include "tools/data/atomic_write.h"

#include "tools/data/data_error.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <unistd.h>

namespace l2d::data {

void write_file_atomically(const std::string& path, const std::string& content) {
    const std::string tmp = path + "." + std::to_string(::getpid()) + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw DataError::at(path, 0, std::string("cannot write: ") + std::strerror(errno));
        out << content;
        out.flush();
        if (!out) {
            std::remove(tmp.c_str());
            throw DataError::at(path, 0, "write failed");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        throw DataError::at(path, 0, "cannot rename temporary file into place: " + why);
    }
}

}  // namespace l2d::data
