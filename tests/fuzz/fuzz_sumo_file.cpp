// Fuzz target: SUMO input files, plain or gzip-compressed (bridge/sumo_file.h, what the network
// scan and the additional-file rewrite read). Any input must either give its text or throw the
// project's InputError (a corrupt or truncated gzip stream, text above the cap); where both
// readers give text without NUL bytes, the streamed lines joined by '\n' equal the whole text.
#include "bridge/sumo_file.h"
#include "common/error.h"
#include "tests/fuzz/fuzz_input.h"

#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = l2d::fuzz::input_file(data, size, ".xml.gz");
    std::string text;
    bool whole = false;
    try {
        text = l2d::read_sumo_file(path, 1 << 20, "fuzz input");
        whole = true;
        if (text.size() > (1u << 20)) std::abort();
    } catch (const l2d::InputError&) {
    }
    try {
        l2d::SumoFileLines lines(path, "fuzz input");
        std::string line, joined;
        bool first = true;
        for (std::size_t n = 0; lines.next(line); ++n) {
            joined += (first ? "" : "\n") + line;
            first = false;
            if (joined.size() > (2u << 20)) return 0;  // beyond the whole reader's cap
        }
        const bool trailing_newline = !text.empty() && text.back() == '\n';
        const std::string expected = trailing_newline ? text.substr(0, text.size() - 1) : text;
        if (whole && text.find('\0') == std::string::npos && joined != expected) std::abort();
    } catch (const l2d::InputError&) {
    }
    return 0;
}
