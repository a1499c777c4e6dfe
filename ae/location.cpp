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

SourceLocation locate_from(const std::vector<Arrival> &a, const LocationSettings &s, const Vec3d &x0, double t0) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (a.size() < 4 || !(s.speed > 0.0))
        return SourceLocation{{nan, nan, nan}, nan, nan, 0, false};
    return solve_from(a, s, Eigen::Vector4d{x0.x, x0.y, x0.z, t0});
}

Association associate(const std::vector<Pick> &picks, const std::vector<Vec3d> &sensors, const AssociationSettings &s) {
    Association best;
    std::size_t most = 0;
    double tightest = std::numeric_limits<double>::infinity();
    const int n = std::max(s.nodes, 2);
    const std::size_t m = picks.size();
    std::vector<std::pair<double, std::size_t>> reduced(m); // (t - travel, pick)
    std::vector<std::size_t> in_window(sensors.size(), 0);
    for (int ix = 0; ix < n; ++ix)
        for (int iy = 0; iy < n; ++iy)
            for (int iz = 0; iz < n; ++iz) {
                const auto at = [&](double lo, double hi, int i) { return lo + (hi - lo) * i / (n - 1); };
                const Vec3d node{at(s.lo.x, s.hi.x, ix), at(s.lo.y, s.hi.y, iy), at(s.lo.z, s.hi.z, iz)};
                for (std::size_t q = 0; q < m; ++q)
                    reduced[q] = {picks[q].time - norm(node - sensors[picks[q].sensor]) / s.speed, q};
                std::sort(reduced.begin(), reduced.end());
                // windows of width 2 tolerance over the reduced times: sensors counted once each
                std::fill(in_window.begin(), in_window.end(), 0);
                std::size_t distinct = 0, first = 0;
                for (std::size_t last = 0; last < m; ++last) {
                    if (in_window[picks[reduced[last].second].sensor]++ == 0)
                        ++distinct;
                    while (reduced[last].first - reduced[first].first > 2.0 * s.tolerance)
                        if (--in_window[picks[reduced[first++].second].sensor] == 0)
                            --distinct;
                    const double origin = 0.5 * (reduced[first].first + reduced[last].first);
                    if (distinct < most || origin < s.t0_from || origin > s.t0_to)
                        continue;
                    // one pick per sensor: the one nearest the window's middle
                    std::vector<std::size_t> chosen(sensors.size(), m);
                    for (std::size_t q = first; q <= last; ++q) {
                        const std::size_t k = picks[reduced[q].second].sensor;
                        if (chosen[k] == m ||
                            std::abs(reduced[q].first - origin) <
                                std::abs(picks[chosen[k]].time - origin - norm(node - sensors[k]) / s.speed))
                            chosen[k] = reduced[q].second;
                    }
                    double spread = 0.0;
                    for (std::size_t k = 0; k < sensors.size(); ++k)
                        if (chosen[k] < m) {
                            const double r = picks[chosen[k]].time - norm(node - sensors[k]) / s.speed - origin;
                            spread += r * r;
                        }
                    if (distinct > most || spread < tightest) {
                        most = distinct;
                        tightest = spread;
                        best.node = node;
                        best.origin = origin;
                        best.picks.clear();
                        for (std::size_t k = 0; k < sensors.size(); ++k)
                            if (chosen[k] < m)
                                best.picks.push_back(chosen[k]);
                    }
                }
            }
    return best;
}

RobustLocation locate_rejecting(const std::vector<Arrival> &arrivals, const LocationSettings &s, const Vec3d &x0,
                                double t0, std::size_t fewest, double limit) {
    RobustLocation out;
    for (std::size_t k = 0; k < arrivals.size(); ++k)
        out.kept.push_back(k);
    std::vector<Arrival> used = arrivals;
    out.location = locate_from(used, s, x0, t0);
    while (used.size() > fewest && std::isfinite(out.location.rms)) {
        std::size_t worst = 0;
        double largest = -1.0;
        for (std::size_t q = 0; q < used.size(); ++q) {
            const double r =
                std::abs(used[q].time - out.location.origin_time - norm(out.location.x - used[q].sensor) / s.speed);
            if (r > largest) {
                largest = r;
                worst = q;
            }
        }
        if (largest <= limit)
            break;
        used.erase(used.begin() + static_cast<std::ptrdiff_t>(worst));
        out.kept.erase(out.kept.begin() + static_cast<std::ptrdiff_t>(worst));
        out.location = locate_from(used, s, out.location.x, out.location.origin_time);
    }
    return out;
}

} // namespace aedem::ae
