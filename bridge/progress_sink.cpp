#include "bridge/progress_sink.h"

#include "common/format.h"

#include <stdexcept>

namespace l2d {

ProgressSink::ProgressSink(std::ostream& out, double duration_s, double every_wall_s)
    : out_(out), duration_s_(duration_s), every_wall_s_(every_wall_s), started_(std::chrono::steady_clock::now()) {
    if (!(every_wall_s > 0)) throw std::invalid_argument("ProgressSink: every_wall_s must be > 0");
    next_ = started_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(every_wall_s_));
}

void ProgressSink::record(double t_s, std::span<const VehicleSample> samples) {
    if (++ticks_ % 256 != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return;
    next_ = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(every_wall_s_));
    out_ << "learn2drive run: " << format_fixed(t_s, 0) << " s simulated";
    if (duration_s_ > 0) out_ << " (of " << format_fixed(duration_s_, 0) << " s)";
    out_ << ", " << samples.size() << " vehicles present, "
         << format_fixed(std::chrono::duration<double>(now - started_).count(), 1) << " s wall" << std::endl;
}

}  // namespace l2d
