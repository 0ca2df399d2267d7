// The one error type of the data library: a malformed or unusable input file, or an invalid
// request on the loaded data. The message is a single line that names the file, the line (when
// there is one) and the problem, e.g. "handling_part22.csv:17: column 'IVS3': not a number 'x'".
// The CLI prints it on stderr and exits with code 2.
#pragma once

#include <stdexcept>
#include <string>

namespace l2d::data {

class DataError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
    /// "<file>:<line>: <problem>" (line <= 0 omits it).
    static DataError at(const std::string& file, long line, const std::string& problem) {
        return DataError(line > 0 ? file + ":" + std::to_string(line) + ": " + problem
                                  : file + ": " + problem);
    }
};

}  // namespace l2d::data
