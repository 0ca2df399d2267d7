// Subcommands of the `learn2drive` binary, registered by name from their own files
// (cmd_*.cpp, compiled directly into the executable so their static registrations are kept).
#pragma once

#include "common/error.h"
#include "common/registry.h"

#include <boost/program_options.hpp>

#include <functional>
#include <string>
#include <vector>

namespace l2d::cli {

/// A subcommand receives its own arguments (argv[0] is the subcommand name) and returns an exit
/// code. Errors it throws are caught once, in main(): an l2d::Error (and a Boost option error,
/// as bad input) prints "learn2drive <command>: <message>" and exits with the error's code;
/// anything else is an internal error (exit code 1).
using CommandMain = std::function<int(const std::vector<std::string>& args)>;

struct Command {
    CommandMain main;
    bool has_actions = false;  ///< args[1] names an action (`data lead-profile`): messages name it too
    int operator()(const std::vector<std::string>& args) const { return main(args); }
};

class CommandRegistry : public Registry<Command> {
public:
    static CommandRegistry& instance();

private:
    CommandRegistry() : Registry("command") {}
};

struct CommandRegistrar {
    CommandRegistrar(const std::string& name, const std::string& summary, CommandMain fn, bool has_actions = false) {
        CommandRegistry::instance().add(name, summary, Command{std::move(fn), has_actions});
    }
};

/// Parses `tokens` against `desc` (no positional arguments): a bare word that no option takes
/// throws InputError "unexpected argument 'w'" (Boost would keep it as a positional token that
/// store() silently drops). Option errors throw boost::program_options::error.
boost::program_options::parsed_options parse_strictly(const std::vector<std::string>& tokens,
                                                      const boost::program_options::options_description& desc);

/// Parses a subcommand's own options (args[0] is the subcommand) into vm (parse_strictly). With --help it prints
/// `usage`, a blank line and the options, and returns false; otherwise it returns true. Option
/// errors throw boost::program_options::error (main() prints it and exits kExitBadInput).
bool parse_subcommand_options(const std::vector<std::string>& args, const boost::program_options::options_description& desc,
                        const std::string& usage, boost::program_options::variables_map& vm);

}  // namespace l2d::cli
