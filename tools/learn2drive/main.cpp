// learn2drive: one binary, one subcommand per registered name (see command.h).
#include "common/build_info.h"
#include "common/error.h"
#include "tools/learn2drive/command.h"

#include <exception>
#include <iostream>

namespace l2d::cli {
CommandRegistry& CommandRegistry::instance() {
    static CommandRegistry registry;
    return registry;
}

boost::program_options::parsed_options parse_strictly(const std::vector<std::string>& tokens,
                                                      const boost::program_options::options_description& desc) {
    namespace po = boost::program_options;
    po::parsed_options parsed = po::command_line_parser(tokens).options(desc).run();
    // A stray value ("run --phi 0.5 0.7", "run --save-sumocfg FILE") ran without a word before.
    for (const po::option& o : parsed.options)
        if (o.position_key >= 0 || o.string_key.empty())
            throw InputError("unexpected argument '" + (o.value.empty() ? std::string() : o.value.front()) +
                             "' (every value belongs to an option; see --help)");
    return parsed;
}

bool parse_subcommand_options(const std::vector<std::string>& args, const boost::program_options::options_description& desc,
                        const std::string& usage, boost::program_options::variables_map& vm) {
    namespace po = boost::program_options;
    po::store(parse_strictly(std::vector<std::string>(args.begin() + 1, args.end()), desc), vm);
    if (vm.count("help")) {
        std::cout << usage << "\n\n" << desc << '\n';
        return false;
    }
    po::notify(vm);
    return true;
}
}  // namespace l2d::cli

namespace {
void print_usage(std::ostream& out) {
    out << "usage: learn2drive <command> [options]   (learn2drive <command> --help for its options)\n"
           "       learn2drive --version                 (version and git commit of this build)\n\n"
           "commands:\n";
    for (const auto& [name, cmd] : l2d::cli::CommandRegistry::instance().entries())
        out << "  " << name << "  " << cmd.summary << '\n';
}
}  // namespace

int main(int argc, char** argv) {
    using namespace l2d;
    using namespace l2d::cli;
    if (argc < 2) {
        print_usage(std::cerr);
        return kExitBadInput;
    }
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
        print_usage(std::cout);
        return kExitOk;
    }
    if (name == "--version") {
        std::cout << "learn2drive " << build_version() << " (git " << build_git_commit() << ")\n";
        return kExitOk;
    }
    const auto& registry = CommandRegistry::instance();
    if (!registry.contains(name)) {
        std::cerr << "learn2drive: unknown command '" << printable_message(name) << "'\n";
        print_usage(std::cerr);
        return kExitBadInput;
    }
    std::vector<std::string> args(argv + 1, argv + argc);
    const Command& command = registry.at(name).factory;
    const std::string label = "learn2drive " + name + (command.has_actions && args.size() > 1 ? " " + args[1] : "");
    // The one catch of every command.
    try {
        return command(args);
    } catch (const l2d::Error& e) {
        std::cerr << printable_message(label) << ": " << e.what() << '\n';  // what() is printable already
        return e.exit_code();
    } catch (const boost::program_options::error& e) {  // it echoes the user's option values
        std::cerr << printable_message(label) << ": " << printable_message(e.what()) << '\n';
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::cerr << printable_message(label) << ": internal error: " << printable_message(e.what()) << '\n';
        return kExitInternalError;
    }
}
