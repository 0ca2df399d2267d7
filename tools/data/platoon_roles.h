// Platoon roles in a data file, as in the seed paper's 5-vehicle setup: element 0 is the lead
// (platoon vehicle v1, replayed from data), element 1 the "AV-role" human (v2), elements 2.. the
// human followers (v3, v4, ...). Element i+1 is the vehicle whose segments name element i as
// leader (the one with most such samples).
#pragma once

#include "tools/data/trajectory.h"

#include <cstddef>
#include <string>
#include <vector>

namespace l2d::data {

/// lead_id "" picks the lowest-numbered vehicle (numeric ids, else file order) with data that
/// has a follower. Throws DataError when the chain has fewer than `size` vehicles.
std::vector<std::string> platoon_chain(const Dataset& data, const std::string& lead_id, std::size_t size);

/// "v1", "v2", ... for chain position 0, 1, ...
std::string platoon_name(std::size_t position);

}  // namespace l2d::data
