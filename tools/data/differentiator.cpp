#include "tools/data/differentiator.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace l2d::data {

std::vector<double> smoothed_derivative(const std::vector<double>& y, double dt_s,
                                        double half_window_s) {
    const std::size_t n = y.size();
    std::vector<double> dy(n, 0.0);
    if (n < 2) return dy;
    if (n == 2) {
        dy[0] = dy[1] = (y[1] - y[0]) / dt_s;
        return dy;
    }
    const auto h = static_cast<std::size_t>(std::max(1.0, std::round(half_window_s / dt_s)));
    const std::size_t width = std::min(n, 2 * h + 1);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t lo = std::min(i > h ? i - h : 0, n - width);
        // Normal equations of y ~ c0 + c1 u + c2 u^2 in u = (k - i) dt; the slope at u = 0 is c1.
        double s0 = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, t0 = 0, t1 = 0, t2 = 0;
        for (std::size_t k = lo; k < lo + width; ++k) {
            const double u = (static_cast<double>(k) - static_cast<double>(i)) * dt_s;
            const double u2 = u * u;
            s0 += 1;
            s1 += u;
            s2 += u2;
            s3 += u2 * u;
            s4 += u2 * u2;
            t0 += y[k];
            t1 += u * y[k];
            t2 += u2 * y[k];
        }
        // Cramer's rule for c1 in [[s0 s1 s2][s1 s2 s3][s2 s3 s4]] c = [t0 t1 t2].
        const double det = s0 * (s2 * s4 - s3 * s3) - s1 * (s1 * s4 - s3 * s2) + s2 * (s1 * s3 - s2 * s2);
        const double det1 = s0 * (t1 * s4 - s3 * t2) - t0 * (s1 * s4 - s3 * s2) + s2 * (s1 * t2 - t1 * s2);
        dy[i] = det1 / det;
    }
    return dy;
}

}  // namespace l2d::data
