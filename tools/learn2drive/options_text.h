// Option values as text, for run manifests.
#pragma once

#include <boost/program_options.hpp>

#include <map>
#include <string>

namespace l2d::cli {

/// Every option in `vm` (given or defaulted) rendered as text; lists are comma-joined.
std::map<std::string, std::string> options_as_text(const boost::program_options::variables_map& vm);

}  // namespace l2d::cli
