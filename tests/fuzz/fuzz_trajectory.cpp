// Fuzz target: one trajectory loader (tools/data/), chosen at compile time by L2D_FUZZ_FORMAT
// ("openacc", "ared", "circles"; "auto" goes through load_dataset's layout detection). Any input
// must either load or throw DataError (= InputError); a loaded data set is then resampled to the
// engines' 1/30 s as calibrate --dt does, which must succeed or throw DataError too.
#include "tests/fuzz/fuzz_input.h"
#include "tools/data/data_error.h"
#include "tools/data/load_dataset.h"
#include "tools/data/resample.h"

#include <cmath>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const l2d::data::Dataset d =
            l2d::data::load_dataset(l2d::fuzz::input_file(data, size, ".csv"), L2D_FUZZ_FORMAT);
        for (const auto& v : d.vehicles)
            for (const auto& s : v.segments) {
                if (s.size() < l2d::data::kMinSegmentSamples || s.accel_mps2.size() != s.size()) std::abort();
                for (double a : s.accel_mps2)
                    if (!std::isfinite(a)) std::abort();
            }
        l2d::data::resample(d, 1.0 / 30.0);
    } catch (const l2d::data::DataError&) {
    }
    return 0;
}
