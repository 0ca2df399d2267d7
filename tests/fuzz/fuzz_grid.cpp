// Fuzz target: the sweep's grid-file parser (tools/sweep/grid.h) and what the sweep makes of a
// grid: point ids and the per-point config text that `learn2drive run --config` reads. Any input
// must parse or throw InputError; a parsed grid has between 1 and 1,000,000 points.
#include "tests/fuzz/fuzz_input.h"
#include "tools/sweep/grid.h"
#include "tools/sweep/point_id.h"

#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const l2d::sweep::Grid g = l2d::sweep::parse_grid(std::string(l2d::fuzz::as_text(data, size)), "fuzz.grid");
        const std::size_t n = g.size();
        if (n < 1 || n > 1'000'000) std::abort();
        for (std::size_t i : {std::size_t{0}, n / 2, n - 1}) {
            const l2d::sweep::Point p = g.point(i);
            if (p.settings.size() != g.axes.size()) std::abort();
            l2d::sweep::point_id(p);
            l2d::sweep::point_config_text(p);
        }
    } catch (const l2d::InputError&) {
    }
    return 0;
}
