#include "tools/sweep/progress.h"

#include "common/format.h"

#include <cmath>
#include <cstdio>

namespace l2d::sweep {

Progress::Progress(std::ostream& out, bool bar, std::size_t to_run, std::size_t skipped, int workers,
                   std::size_t shared)
    : out_(out), bar_(bar), to_run_(to_run), start_(std::chrono::steady_clock::now()) {
    out_ << "sweep: " << to_run + skipped + shared << " points, " << skipped << " already done, "
         << (shared ? std::to_string(shared) + " sharing another's run, " : "") << "running " << to_run
         << " with " << workers << " worker" << (workers == 1 ? "" : "s") << '\n';
    if (bar_ && to_run_ > 0) draw();
    out_.flush();
}

double Progress::eta_s() const {
    if (done_ == 0) return -1;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    // Throughput so far (points per wall second) already accounts for the parallel workers.
    return elapsed / static_cast<double>(done_) * static_cast<double>(to_run_ - done_);
}

std::string Progress::clock_text(double seconds) {
    const long s = std::lround(std::max(0.0, seconds));
    char buf[32];
    if (s >= 3600)
        std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
    else
        std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
    return buf;
}

void Progress::draw() {
    constexpr int kWidth = 30;
    const double frac = to_run_ ? static_cast<double>(done_) / static_cast<double>(to_run_) : 1.0;
    const int filled = static_cast<int>(frac * kWidth);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = eta_s();
    out_ << "\r[" << std::string(filled, '#') << std::string(kWidth - filled, '.') << "] " << done_ << '/' << to_run_
         << ' ' << static_cast<int>(frac * 100) << "%  elapsed " << clock_text(elapsed) << "  ETA "
         << (eta < 0 ? std::string("--:--") : clock_text(eta));
    if (failed_) out_ << "  failed " << failed_;
    out_ << "\x1b[K";  // clear the rest of the line
    out_.flush();
}

void Progress::point_finished(const std::string& what, double seconds, bool ok) {
    ++done_;
    if (!ok) ++failed_;
    if (bar_) {
        if (!ok) out_ << "\r\x1b[K" << what << " FAILED\n";
        draw();
        return;
    }
    const std::string buf = format_fixed(seconds, 1) + " s";
    const double eta = eta_s();
    out_ << "sweep: " << done_ << '/' << to_run_ << ' ' << what << (ok ? " done in " : " FAILED after ") << buf
         << ", ETA " << clock_text(eta) << '\n';
    out_.flush();
}

void Progress::finish() {
    if (bar_ && to_run_ > 0) out_ << '\n';
    out_.flush();
}

}  // namespace l2d::sweep
