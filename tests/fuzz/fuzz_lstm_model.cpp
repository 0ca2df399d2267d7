// Fuzz target: the LSTM model loader (controller/lstm_model.h). Each input is parsed twice: as
// it is (the checksum must reject nearly every mutant), and with its checksum line recomputed, so
// that the fuzzer reaches the content checks behind the checksum. A model that loads is built
// into a network and stepped once. Errors must be ControllerError (an InputError).
#include "controller/lstm_model.h"
#include "controller/registry.h"
#include "tests/fuzz/fuzz_input.h"

#include <cstdio>
#include <memory>
#include <string>

namespace {
void parse_and_step(std::string_view text) {
    try {
        const l2d::LstmModelData d = l2d::parse_lstm_model(text, "fuzz.l2dm");
        const auto net = std::make_unique<l2d::LstmNetwork>(d);
        l2d::LstmState state;
        l2d::Observation obs;
        obs.gap_m = 20.0;
        obs.speed_mps = 10.0;
        obs.leader_speed_mps = 11.0;
        net->step(obs, 0.5, state);
    } catch (const l2d::InputError&) {
    }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text = l2d::fuzz::as_text(data, size);
    parse_and_step(text);
    const std::size_t cs = text.rfind("\nchecksum ");
    std::string fixed(cs == std::string_view::npos ? text : text.substr(0, cs + 1));
    if (!fixed.empty() && fixed.back() != '\n') fixed += '\n';
    char line[64];
    std::snprintf(line, sizeof line, "checksum fnv1a64 %016llx\n", static_cast<unsigned long long>(l2d::fnv1a64(fixed)));
    parse_and_step(fixed + line);
    return 0;
}
