// ProgressSink: one line per wall-time period, on every 256th tick at most, naming the simulated
// time, the run's duration when it has one and the vehicles present; it reads no road field.
#include "bridge/progress_sink.h"

#include <gtest/gtest.h>

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace l2d {
namespace {

int lines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

TEST(ProgressSink, ALinePerPeriodWithTimeDurationAndVehicles) {
    std::ostringstream out;
    ProgressSink sink(out, 86400.0, 1e-9);  // a period shorter than 256 ticks take
    const std::vector<VehicleSample> three(3);
    for (int k = 1; k < 256; ++k) sink.record(0.1 * k, three);
    EXPECT_EQ(out.str(), "") << "the clock is read every 256 ticks only";
    sink.record(25.6, three);
    EXPECT_EQ(lines(out.str()), 1);
    EXPECT_EQ(out.str().rfind("learn2drive run: 26 s simulated (of 86400 s), 3 vehicles present, ", 0), 0u) << out.str();
    EXPECT_EQ(sink.reads_at(0.0).position, false);
    EXPECT_EQ(sink.reads_at(0.0).lane, false);

    std::ostringstream slow;
    ProgressSink hourly(slow, 0.0, 3600.0);
    for (int k = 1; k <= 2560; ++k) hourly.record(0.1 * k, three);
    EXPECT_EQ(slow.str(), "") << "nothing before its period has passed";

    std::ostringstream open;
    ProgressSink no_end(open, 0.0, 1e-9);
    for (int k = 1; k <= 256; ++k) no_end.record(0.1 * k, {});
    EXPECT_EQ(open.str().rfind("learn2drive run: 26 s simulated, 0 vehicles present, ", 0), 0u) << open.str();
    EXPECT_THROW(ProgressSink(open, 0.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace l2d
