// Fuzz target: the IDM parameter file reader of `run --idm-params` (load_idm_params_file,
// bridge/scenario.h), the file `learn2drive calibrate` writes (tools/data/idm_params_file.h).
// Any input must load or throw InputError; loaded parameters pass the IDM's own validation.
#include "bridge/scenario.h"
#include "tests/fuzz/fuzz_input.h"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        l2d::ScenarioOptions options;
        l2d::load_idm_params_file(l2d::fuzz::input_file(data, size, ".csv"), options);
        l2d::validate(options.default_idm);
        for (const auto& [vehicle, p] : options.idm_by_vehicle) l2d::validate(p);
    } catch (const l2d::InputError&) {
    }
    return 0;
}
