#include "tools/data/load_dataset.h"

#include "tools/data/ared_loader.h"
#include "tools/data/circles_loader.h"
#include "tools/data/data_error.h"
#include "tools/data/openacc_loader.h"

#include "common/input_file.h"

#include <fstream>

namespace l2d::data {

Dataset load_dataset(const std::string& path, const std::string& format) {
    if (format == "openacc") return load_openacc(path);
    if (format == "ared") return load_ared(path);
    if (format == "circles") return load_circles(path);
    if (format != "auto")
        throw DataError("unknown data format '" + format + "' (known: auto, openacc, ared, circles)");
    check_regular_file(path, kMaxTrajectoryFileBytes, "data file");  // an ifstream on a FIFO would block
    std::ifstream in(path);
    if (!in) throw DataError::at(path, 0, "cannot open file");
    std::string first;
    std::getline(in, first);
    if (first.compare(0, 3, "\xEF\xBB\xBF") == 0) first.erase(0, 3);  // a UTF-8 byte order mark (CsvReader drops it too)
    if (first.rfind("Date,", 0) == 0) return load_openacc(path);
    if (first.find("veh_id") != std::string::npos) return load_ared(path);
    if (first.rfind("Time,", 0) == 0 && first.find("SpaceGap") != std::string::npos) return load_circles(path);
    throw DataError::at(path, 1,
                        "unknown layout: neither OpenACC ('Date,...'), ARED (header with veh_id) nor CIRCLES "
                        "('Time,...' header with SpaceGap)");
}

}  // namespace l2d::data
