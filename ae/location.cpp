#include "ae/location.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace aedem::ae {

namespace {

double squared_residuals(const std::vector<Arrival> &a, const Eigen::Vector4d &u, double v) {
    double sum = 0.0;
    for (const Arrival &k : a) {
        const double r = k.time - u[3] - norm(Vec3d{u[0], u[1], u[2]} - k.sensor) / v;
        sum += r * r;
    }
    return sum;
}

SourceLocation solve_from(const std::vector<Arrival> &a, const LocationSettings &s, Eigen::Vector4d u) {
    const double v = s.speed;
    const std::size_t n = a.size();
    // unknowns scaled alike: the origin time as a distance (v t0). The normal equations are summed row by
    // row in fixed-size 4 x 4 form: no dynamic matrix product (whose AVX-512 packing GCC 12 warns about).
    double lambda = 1e-3, cost = squared_residuals(a, u, v);
    SourceLocation out;
    for (out.iterations = 0; out.iterations < s.max_iterations; ++out.iterations) {
        Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
        Eigen::Vector4d jtr = Eigen::Vector4d::Zero();
        for (std::size_t k = 0; k < n; ++k) {
            const Vec3d d = Vec3d{u[0], u[1], u[2]} - a[k].sensor;
            const double dist = std::max(norm(d), 1e-12);
            const double res = v * (a[k].time - u[3]) - dist; // in m
            // d(dist + v t0) / d(x, y, z, v t0)
            const Eigen::Vector4d row{d.x / dist, d.y / dist, d.z / dist, 1.0};
            jtj.noalias() += row * row.transpose();
            jtr += row * res;
        }
        bool improved = false;
        Eigen::Vector4d step = Eigen::Vector4d::Zero();
        for (int tries = 0; tries < 30 && !improved; ++tries) {
            Eigen::Matrix4d damped = jtj;
            for (int c = 0; c < 4; ++c)
                damped(c, c) *= 1.0 + lambda;
            step = damped.ldlt().solve(jtr);
            Eigen::Vector4d trial = u;
            trial.head<3>() += step.head<3>();
            trial[3] += step[3] / v;
            const double c = squared_residuals(a, trial, v);
            if (std::isfinite(c) && c <= cost) {
                u = trial;
                cost = c;
                lambda = std::max(lambda / 10.0, 1e-12);
                improved = true;
            } else {
                lambda *= 10.0;
            }
        }
        if (!improved || step.head<3>().norm() < s.tolerance) {
            out.converged = improved || cost == 0.0 || step.head<3>().norm() < s.tolerance;
            break;
        }
    }
    out.x = {u[0], u[1], u[2]};
    out.origin_time = u[3];
    out.rms = std::sqrt(cost / static_cast<double>(n));
    return out;
}

} // namespace

SourceLocation locate(const std::vector<Arrival> &a, const LocationSettings &s) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (a.size() < 4 || !(s.speed > 0.0))
        return SourceLocation{{nan, nan, nan}, nan, nan, 0, false};
    Vec3d centre{};
    for (const Arrival &k : a)
        centre += k.sensor;
    centre = centre * (1.0 / static_cast<double>(a.size()));
    // starts: the sensors' centroid and, between it and each of the two
    // earliest sensors, the midpoint (the source is nearest the first sensors)
    std::vector<std::size_t> order(a.size());
    for (std::size_t k = 0; k < order.size(); ++k)
        order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t p, std::size_t q) { return a[p].time < a[q].time; });
    std::vector<Vec3d> starts{centre, 0.5 * (centre + a[order[0]].sensor), 0.5 * (centre + a[order[1]].sensor)};
    SourceLocation best;
    best.rms = std::numeric_limits<double>::infinity();
    for (const Vec3d &x0 : starts) {
        const double t0 = a[order[0]].time - norm(a[order[0]].sensor - x0) / s.speed;
        const SourceLocation l = solve_from(a, s, Eigen::Vector4d{x0.x, x0.y, x0.z, t0});
        if (l.rms < best.rms)
            best = l;
    }
    return best;
}

} // namespace aedem::ae
