// The data library's errors are the project's InputError (common/error.h): a malformed or
// unusable input file, or an invalid request on the loaded data, exit code 2. The message is a
// single line that names the file, the line (when there is one) and the problem, e.g.
// "handling_part22.csv:17: column 'IVS3': not a number 'x'" (DataError::at(file, line, problem)).
#pragma once

#include "common/error.h"

namespace l2d::data {

using DataError = InputError;

}  // namespace l2d::data
