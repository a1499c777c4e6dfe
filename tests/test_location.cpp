// Source location from arrival times: exact without noise, and with noise
// an error spread that matches the linearised (Cramer-Rao) prediction.
#include "ae/location.hpp"
#include "core/random.hpp"

#include <doctest/doctest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace aedem;
using namespace aedem::ae;

namespace {

// eight sensors on the four lateral faces of a 50 x 50 x 100 mm prism, two heights
std::vector<Vec3d> sensors() {
    std::vector<Vec3d> s;
    for (double z : {0.03, 0.07}) {
        s.push_back({0.05, 0.025, z});
        s.push_back({0.0, 0.02, z + 0.01});
        s.push_back({0.03, 0.05, z - 0.01});
        s.push_back({0.015, 0.0, z});
    }
    return s;
}

std::vector<Arrival> arrivals(const std::vector<Vec3d> &s, const Vec3d &x, double t0, double v, double noise,
                              Random &rng) {
    std::vector<Arrival> a;
    for (const Vec3d &p : s)
        a.push_back({p, t0 + norm(p - x) / v + (noise > 0.0 ? rng.normal(0.0, noise) : 0.0)});
    return a;
}

// sqrt(trace) of the position block of sigma^2 (J^T J)^-1, J the derivatives of
// the arrival times by (x, y, z, t0): the spread least squares reaches for
// small Gaussian noise
double predicted_rms_error(const std::vector<Vec3d> &s, const Vec3d &x, double v, double noise) {
    Eigen::Matrix4d jtj = Eigen::Matrix4d::Zero();
    for (const Vec3d &p : s) {
        const Vec3d d = x - p;
        const double r = norm(d);
        const Eigen::Vector4d row{d.x / (r * v), d.y / (r * v), d.z / (r * v), 1.0};
        jtj += row * row.transpose();
    }
    const Eigen::Matrix4d cov = jtj.inverse() * noise * noise;
    return std::sqrt(cov(0, 0) + cov(1, 1) + cov(2, 2));
}

} // namespace

TEST_CASE("location: noise-free arrivals give the source back, from anywhere in the specimen") {
    const std::vector<Vec3d> s = sensors();
    Random rng(5);
    const double v = 3200.0;
    for (int trial = 0; trial < 50; ++trial) {
        const Vec3d x{rng.uniform(0.005, 0.045), rng.uniform(0.005, 0.045), rng.uniform(0.01, 0.09)};
        const SourceLocation l = locate(arrivals(s, x, 1e-3, v, 0.0, rng), LocationSettings{v});
        CHECK(l.converged);
        CHECK(norm(l.x - x) < 1e-9);
        CHECK(std::abs(l.origin_time - 1e-3) < 1e-12);
    }
}

TEST_CASE("location: with timing noise the error spread is the linearised prediction") {
    const std::vector<Vec3d> s = sensors();
    Random rng(9);
    const double v = 3200.0, noise = 2e-8; // 20 ns: 0.064 mm of travel
    const Vec3d x{0.02, 0.03, 0.045};
    double sum2 = 0.0;
    const int draws = 400;
    for (int d = 0; d < draws; ++d) {
        const SourceLocation l = locate(arrivals(s, x, 0.0, v, noise, rng), LocationSettings{v});
        sum2 += norm2(l.x - x);
    }
    const double rms = std::sqrt(sum2 / draws), predicted = predicted_rms_error(s, x, v, noise);
    MESSAGE("rms location error " << rms * 1e3 << " mm, predicted " << predicted * 1e3 << " mm");
    CHECK(rms > 0.85 * predicted);
    CHECK(rms < 1.15 * predicted);
}

TEST_CASE("location: fewer than four arrivals or no speed cannot be located") {
    Random rng(1);
    std::vector<Vec3d> s = sensors();
    s.resize(3);
    CHECK_FALSE(locate(arrivals(s, {0.02, 0.02, 0.05}, 0.0, 3000.0, 0.0, rng), LocationSettings{3000.0}).converged);
    CHECK(
        std::isnan(locate(arrivals(sensors(), {0.02, 0.02, 0.05}, 0.0, 3000.0, 0.0, rng), LocationSettings{0.0}).x.x));
}
