#pragma once
// The least-squares line y = intercept + slope x, from centred sums.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace aedem::ae {

struct Line {
    double intercept = 0.0, slope = 0.0;
    bool valid = false; // two distinct x at least (else slope 0 and intercept the mean of y)
};

inline Line fit_line(const std::vector<double> &x, const std::vector<double> &y) {
    Line l;
    const std::size_t n = std::min(x.size(), y.size());
    if (n == 0)
        return l;
    double mx = 0.0, my = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        mx += x[k];
        my += y[k];
    }
    mx /= static_cast<double>(n);
    my /= static_cast<double>(n);
    double sxy = 0.0, sxx = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
    }
    l.valid = sxx > 0.0;
    l.slope = l.valid ? sxy / sxx : 0.0;
    l.intercept = my - l.slope * mx;
    return l;
}

} // namespace aedem::ae
