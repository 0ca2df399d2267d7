// Error types of the bridge. Each carries one line that names the file, option or engine and
// the problem; the CLI prints it and exits with code 2 (bad input) or 1 (internal).
#pragma once

#include <stdexcept>

namespace l2d {

/// Bad input: a file or an option. The message names it and says what is wrong.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// An output cannot be written.
class OutputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// The engine failed to load or to step (e.g. SUMO rejected the scenario).
class EngineError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace l2d
