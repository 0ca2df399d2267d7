// learn2drive: one binary, one subcommand per registered name (see command.h).
#include "tools/learn2drive/command.h"

#include <exception>
#include <iostream>

namespace l2d::cli {
std::map<std::string, Command>& commands() {
    static std::map<std::string, Command> table;
    return table;
}

bool parse_subcommand_options(const std::vector<std::string>& args, const boost::program_options::options_description& desc,
                        const std::string& usage, boost::program_options::variables_map& vm) {
    namespace po = boost::program_options;
    po::store(po::command_line_parser(std::vector<std::string>(args.begin() + 1, args.end())).options(desc).run(), vm);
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
    out << "usage: learn2drive <command> [options]   (learn2drive <command> --help for its options)\n\n"
           "commands:\n";
    for (const auto& [name, cmd] : l2d::cli::commands()) out << "  " << name << "  " << cmd.summary << '\n';
}
}  // namespace

int main(int argc, char** argv) {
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
    auto it = commands().find(name);
    if (it == commands().end()) {
        std::cerr << "learn2drive: unknown command '" << name << "'\n";
        print_usage(std::cerr);
        return kExitBadInput;
    }
    std::vector<std::string> args(argv + 1, argv + argc);
    try {
        return it->second.main(args);
    } catch (const std::exception& e) {
        std::cerr << "learn2drive " << name << ": internal error: " << e.what() << '\n';
        return kExitInternalError;
    }
}
