#include "controller/running_mean.h"

#include "controller/checks.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace l2d {

RunningMean::RunningMean(double window_s, const std::string& what) : window_s_(window_s) {
    require_positive(window_s, what);
}

RunningMean::RunningMean(RunningMean&& other) noexcept
    : window_s_(other.window_s_), buffer_(std::move(other.buffer_)), next_(other.next_), filled_(other.filled_),
      sum_(other.sum_), dt_s_(other.dt_s_) {
    other.forget_buffer();
}

RunningMean& RunningMean::operator=(RunningMean&& other) noexcept {
    if (this == &other) return *this;
    window_s_ = other.window_s_;
    buffer_ = std::move(other.buffer_);
    next_ = other.next_;
    filled_ = other.filled_;
    sum_ = other.sum_;
    dt_s_ = other.dt_s_;
    other.forget_buffer();
    return *this;
}

void RunningMean::forget_buffer() noexcept {
    buffer_.clear();
    reset();
    dt_s_ = 0.0;  // sized again on the next push
}

double RunningMean::push(double value, double dt_s) {
    require_step_length(dt_s, "dt_s");
    // Relative tolerance: the same step length recomputed elsewhere (1.0/30 vs 0.0333...) must
    // not trigger a resize.
    if (std::abs(dt_s - dt_s_) > 1e-9 * dt_s) size_window(dt_s);
    if (filled_ < buffer_.size()) {
        sum_ += value;
        ++filled_;
    } else {
        sum_ += value - buffer_[next_];
    }
    buffer_[next_] = value;
    next_ = (next_ + 1) % buffer_.size();
    // The incremental sum gathers rounding error over long runs; re-adding the full buffer once
    // per lap bounds it at O(1) amortised cost. A lap always ends with the buffer full.
    if (next_ == 0) sum_ = std::accumulate(buffer_.begin(), buffer_.end(), 0.0);
    return mean();
}

double RunningMean::mean() const { return filled_ == 0 ? 0.0 : sum_ / static_cast<double>(filled_); }

void RunningMean::reset() {
    next_ = 0;
    filled_ = 0;
    sum_ = 0.0;
}

void RunningMean::size_window(double dt_s) {
    const auto capacity = static_cast<std::size_t>(std::max(1.0, std::round(window_s_ / dt_s)));
    const double carried_mean = mean();
    // Samples of the new dt that cover the duration the old samples covered.
    const auto carried = std::min(
        capacity, static_cast<std::size_t>(std::round(static_cast<double>(filled_) * dt_s_ / dt_s)));
    buffer_.assign(capacity, carried_mean);
    filled_ = carried;
    next_ = carried % capacity;
    sum_ = carried_mean * static_cast<double>(carried);
    dt_s_ = dt_s;
}

}  // namespace l2d
