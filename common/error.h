// common/ is the project's one plumbing library (CMake target l2d_common): errors, atomic files,
// CSV, number formatting, the registry template, the angle parser, the process spawner and the
// checksum, each written once. It sits below controller/ (which must stay free of SUMO), so it
// depends on nothing but the standard library and POSIX; controller <- bridge <- tools all use it.
//
// The one error base of the project: every error a command can report carries the exit code it
// ends with, so each command has a single catch (tools/learn2drive/main.cpp) that prints the
// one-line message and returns that code. Messages name the file, option or engine and the problem.
// They echo what the user gave (a file's line, an option's value), so every message is made
// printable once, here: see printable_message.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace l2d {

/// `text` safe to print on one terminal line: control bytes as \t, \n, \r or \xHH (ESC is
/// \x1b), DEL and bytes that are not valid UTF-8 as \xHH; valid UTF-8 (accented letters in a
/// path) is kept. Printable text comes back unchanged, so escaping twice changes nothing.
std::string printable_message(std::string_view text);

/// A library's multi-line message (SUMO's errors end in a newline and may span several lines) as
/// one line: each line trimmed, empty ones dropped, joined with "; ". printable_message would show
/// the line breaks as a literal \n.
std::string joined_lines(std::string_view text);

/// Exit codes shared by every command.
enum ExitCode : int {
    kExitOk = 0,
    kExitInternalError = 1,  ///< a bug or an unexpected failure
    kExitBadInput = 2,       ///< bad option, missing or malformed file, unwritable output, SUMO load failure
    kExitCollision = 3,      ///< the run finished and its outputs are written, but vehicles collided
};

class Error : public std::runtime_error {
public:
    Error(const std::string& message, int exit_code) : std::runtime_error(printable_message(message)), exit_code_(exit_code) {}
    int exit_code() const { return exit_code_; }

private:
    int exit_code_;
};

/// Bad input: a file or an option. The message names it and says what is wrong.
class InputError : public Error {
public:
    explicit InputError(const std::string& message) : Error(message, kExitBadInput) {}
    /// "<file>:<line>: <problem>" (line <= 0 omits it).
    static InputError at(const std::string& file, long line, const std::string& problem) {
        return InputError(line > 0 ? file + ":" + std::to_string(line) + ": " + problem : file + ": " + problem);
    }
};

/// An output cannot be written (the message names the path and the system's reason). Exit code 2:
/// the output location is the user's choice, as every command has treated it.
class OutputError : public Error {
public:
    explicit OutputError(const std::string& message) : Error(message, kExitBadInput) {}
};

/// The engine failed to load or to step (e.g. SUMO rejected the scenario): exit code 2.
class EngineError : public Error {
public:
    explicit EngineError(const std::string& message) : Error(message, kExitBadInput) {}
};

/// An unexpected failure (a bug, or the system refusing a fork): exit code 1.
class InternalError : public Error {
public:
    explicit InternalError(const std::string& message) : Error(message, kExitInternalError) {}
};

}  // namespace l2d
