// Loads a trajectory file of either supported layout. format "auto" looks at the first line:
// "Date,..." is OpenACC (openacc_loader.h), a header naming veh_id is ARED (ared_loader.h), a
// "Time,..." header naming SpaceGap is CIRCLES I-24 (circles_loader.h).
// Throws DataError naming the file for an unknown format or any loader error.
#pragma once

#include "tools/data/trajectory.h"

#include <string>

namespace l2d::data {

/// format: "auto", "openacc", "ared" or "circles".
Dataset load_dataset(const std::string& path, const std::string& format = "auto");

}  // namespace l2d::data
