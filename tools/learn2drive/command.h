// Subcommands of the `learn2drive` binary, registered by name from their own files
// (cmd_*.cpp, compiled directly into the executable so their static registrations are kept).
#pragma once

#include <boost/program_options.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace l2d::cli {

/// Exit codes shared by every subcommand.
enum ExitCode : int {
    kExitOk = 0,
    kExitInternalError = 1,  ///< a bug or an unexpected failure
    kExitBadInput = 2,       ///< bad option, missing or malformed file, SUMO load failure
    kExitCollision = 3,      ///< the run finished and its outputs are written, but vehicles collided
};

/// A subcommand receives its own arguments (argv[0] is the subcommand name) and returns an exit code.
using CommandMain = std::function<int(const std::vector<std::string>& args)>;

struct Command {
    std::string summary;
    CommandMain main;
};

std::map<std::string, Command>& commands();

struct CommandRegistrar {
    CommandRegistrar(const std::string& name, const std::string& summary, CommandMain fn) {
        commands()[name] = Command{summary, std::move(fn)};
    }
};

/// Parses a subcommand's own options (args[0] is the subcommand) into vm. With --help it prints
/// `usage`, a blank line and the options, and returns false; otherwise it returns true. Option
/// errors throw boost::program_options::error (the caller prints it and exits kExitBadInput).
bool parse_subcommand_options(const std::vector<std::string>& args, const boost::program_options::options_description& desc,
                        const std::string& usage, boost::program_options::variables_map& vm);

}  // namespace l2d::cli
