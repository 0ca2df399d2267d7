// Mean of a signal over the last window_s seconds, fed one sample per controller tick of dt [s]
// (the state of PI with saturation's own-speed average U and of FollowerStopper's leader-speed
// desired speed). Causal: the mean covers the samples received so far, the current one included,
// until window_s is covered, then the last round(window_s / dt) samples (at least one).
// The ring buffer is allocated on the first push and again only when dt changes: it is then
// refilled with the current mean over the duration it already covered (capped at window_s), so
// the mean neither jumps nor claims history it never saw.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace l2d {

class RunningMean {
public:
    /// Throws ControllerError naming `what` unless window_s is finite and > 0.
    explicit RunningMean(double window_s, const std::string& what = "window_s");
    /// Copies hold the same samples. A moved-from mean is as newly constructed (same window, no
    /// samples, no buffer) and usable again: a break-it review's push after a move, even after
    /// reset(), read the moved-out buffer (a segfault in PiSaturation and FollowerStopper too).
    RunningMean(const RunningMean&) = default;
    RunningMean& operator=(const RunningMean&) = default;
    RunningMean(RunningMean&& other) noexcept;
    RunningMean& operator=(RunningMean&& other) noexcept;
    ~RunningMean() = default;
    /// Adds one sample taken dt_s [s] after the previous one; returns the mean after it. Throws
    /// ControllerError unless dt_s is in [kMinStepLength_s, kMaxStepLength_s] = [0.001, 10] s, the
    /// controllers' tick range (controller/checks.h; a review of building on the library: dt_s =
    /// 1e-9 s asked for a buffer of window_s / 1e-9 samples and threw std::bad_alloc).
    double push(double value, double dt_s);
    /// Mean of the samples held; 0 before any sample.
    double mean() const;
    /// Forgets the samples (the buffer's memory is kept).
    void reset();
    double window_s() const { return window_s_; }

private:
    void size_window(double dt_s);
    void forget_buffer() noexcept;  // no samples and no buffer: as newly constructed

    double window_s_;
    std::vector<double> buffer_;  // ring buffer, oldest at next_ once full
    std::size_t next_ = 0;        // slot the next sample goes to
    std::size_t filled_ = 0;      // samples held, <= buffer_.size()
    double sum_ = 0.0;
    double dt_s_ = 0.0;           // dt the buffer was sized for; 0 = not sized yet
};

}  // namespace l2d
