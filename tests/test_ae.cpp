// AE post-processing: event clustering against brute force, magnitudes,
// Gutenberg-Richter b values on synthetic catalogues, the Kaiser point rule.
#include "ae/event_clustering.hpp"
#include "ae/gutenberg_richter.hpp"
#include "ae/kaiser.hpp"
#include "ae/pipeline.hpp"
#include "core/random.hpp"
#include "oracles/event_oracle.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

using namespace aedem;
using namespace aedem::ae;

namespace {

BreakCatalog random_catalogue(std::size_t n, std::uint64_t seed) {
    Random rng(seed);
    BreakCatalog c;
    for (std::size_t k = 0; k < n; ++k) {
        c.time.push_back(rng.uniform(0.0, 1e-3));
        c.x.push_back(rng.uniform(0, 0.1));
        c.y.push_back(rng.uniform(0, 0.1));
        c.z.push_back(rng.uniform(0, 0.1));
        c.energy.push_back(rng.uniform(1e-4, 1e-2));
        c.mode.push_back(rng.uniform() < 0.7 ? 0 : 1);
        c.i.push_back(static_cast<std::uint32_t>(rng.uniform(0, 300)));
        c.j.push_back(static_cast<std::uint32_t>(rng.uniform(0, 300)));
    }
    return c;
}

} // namespace

TEST_CASE("AE events: the swept hash finds the same connected components as brute force") {
    for (std::uint64_t seed : {1u, 2u, 3u})
        for (double lc : {0.005, 0.02})
            for (double tc : {1e-6, 2e-5, 1e-3}) {
                const BreakCatalog c = random_catalogue(1500, seed);
                const EventCatalog fast = cluster_breaks(c, {lc, tc});
                const std::vector<std::int64_t> brute = test::events_by_brute_force(c, {lc, tc});
                CHECK(fast.events.size() ==
                      static_cast<std::size_t>(*std::max_element(brute.begin(), brute.end()) + 1));
                CHECK(fast.event_of_break == brute); // the same components, numbered by start time both ways
            }
}

TEST_CASE("AE events: transitive chains, windows inclusive, per-event sums, order independence") {
    BreakCatalog c;
    // a chain 0-1-2 (each 0.9 Lc and 0.9 Tc apart) and a lone break far away
    for (int k = 0; k < 3; ++k) {
        c.time.push_back(0.9e-6 * k);
        c.x.push_back(0.009 * k);
        c.y.push_back(0);
        c.z.push_back(0);
        c.energy.push_back(1.0 + k);
        c.mode.push_back(k == 2 ? 1 : 0);
        c.i.push_back(k);
        c.j.push_back(k + 1);
    }
    c.time.push_back(0.5e-6);
    c.x.push_back(0.5);
    c.y.push_back(0);
    c.z.push_back(0);
    c.energy.push_back(7.0);
    c.mode.push_back(0);
    c.i.push_back(50);
    c.j.push_back(51);
    const EventCatalog e = cluster_breaks(c, {0.01, 1e-6});
    REQUIRE(e.events.size() == 2);
    const AeEvent &chain = e.events[0];
    CHECK(chain.break_count == 3);
    CHECK(chain.particle_count == 4);
    CHECK(chain.energy == doctest::Approx(6.0));
    CHECK(chain.energy_max == doctest::Approx(3.0));
    CHECK(chain.tensile == 2);
    CHECK(chain.shear == 1);
    CHECK(chain.end_time == doctest::Approx(1.8e-6));
    CHECK(chain.x == doctest::Approx(0.009));
    CHECK(e.events[1].break_count == 1);
    // growth of the chain (paper Fig. 4): particles 2, 3, 4 and breaks 1, 2, 3 at 0, 0.9, 1.8 us
    REQUIRE(e.growth.event.size() == 4);
    CHECK(e.growth.event == std::vector<std::int64_t>{0, 0, 0, 1});
    CHECK(e.growth.particles == std::vector<std::int64_t>{2, 3, 4, 2});
    CHECK(e.growth.breaks == std::vector<std::int64_t>{1, 2, 3, 1});
    CHECK(e.growth.time[2] == doctest::Approx(1.8e-6));
    // reversed input order: same events
    BreakCatalog r = c;
    for (auto *v : {&r.time, &r.x, &r.y, &r.z, &r.energy})
        std::reverse(v->begin(), v->end());
    std::reverse(r.mode.begin(), r.mode.end());
    std::reverse(r.i.begin(), r.i.end());
    std::reverse(r.j.begin(), r.j.end());
    const EventCatalog er = cluster_breaks(r, {0.01, 1e-6});
    REQUIRE(er.events.size() == 2);
    CHECK(er.events[0].energy == doctest::Approx(6.0));
}

TEST_CASE("magnitude: paper eq. 5 with log10 and joules") {
    CHECK(magnitude_from_energy(std::pow(10.0, 4.8)) == doctest::Approx(0.0));
    CHECK(magnitude_from_energy(1.0) == doctest::Approx(-3.2));
    CHECK(magnitude_from_energy(1e3) - magnitude_from_energy(1.0) == doctest::Approx(2.0)); // 10^3 in energy = 2 units
}

TEST_CASE("Gutenberg-Richter: b recovered from a synthetic catalogue (b = 1.0 and 2.3)") {
    for (double b_true : {1.0, 2.3}) {
        Random rng(17);
        std::vector<double> m;
        for (int k = 0; k < 5000; ++k) {
            // exponential magnitudes above -4.0 rounded to 0.1: Aki-Utsu with the dm/2 correction applies
            const double v = -4.05 - std::log10(1.0 - rng.uniform()) / b_true;
            m.push_back(std::round(v * 10.0) / 10.0);
        }
        const GutenbergRichter g = gutenberg_richter(m, 0.1, 500, 3);
        MESSAGE("b = " << b_true << ": MLE " << g.b_mle << " +- " << g.b_shi_bolt << " [" << g.b_bootstrap_low << ", "
                       << g.b_bootstrap_high << "], LSQ " << g.b_lsq << ", Mc " << g.mc << " (max curvature "
                       << g.mc_max_curvature << ", goodness of fit " << g.mc_goodness_of_fit << ")");
        CHECK(g.valid);
        CHECK(g.mc_max_curvature == doctest::Approx(-4.0));
        CHECK(std::abs(g.b_mle - b_true) < 3.0 * g.b_shi_bolt + 0.02);
        CHECK(g.b_bootstrap_low < g.b_mle);
        CHECK(g.b_bootstrap_high > g.b_mle);
        CHECK(g.b_shi_bolt == doctest::Approx(b_true / std::sqrt(static_cast<double>(g.events_above_mc))).epsilon(0.2));
        CHECK(std::abs(g.b_lsq - b_true) < 0.15 * b_true);
        CHECK(g.cumulative.front() == 5000);
        CHECK(std::accumulate(g.count.begin(), g.count.end(), std::int64_t{0}) == 5000);
    }
}

namespace {

// Standard normal CDF: the detection probability of a magnitude below completeness.
double normal_cdf(double z) {
    return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

// A G-R catalogue (b, magnitudes from mc_true - 1) seen through a detector
// that misses small events with the usual normal-CDF detection curve
// (Ogata & Katsura 1993), width 0.1, which reaches 99 % at mc_true (the
// completeness magnitude by definition), binned to 0.1, with about
// `complete` events above mc_true.
std::vector<double> incomplete_catalogue(double b, double mc_true, int complete, Random &rng) {
    std::vector<double> m;
    const double m0 = mc_true - 1.0;
    const double total = static_cast<double>(complete) * std::pow(10.0, b * (mc_true - 0.05 - m0));
    for (int k = 0; k < static_cast<int>(total); ++k) {
        const double v = m0 - 0.05 - std::log10(1.0 - rng.uniform()) / b;
        if (rng.uniform() > normal_cdf((v - mc_true) / 0.1 + 2.326))
            continue;
        m.push_back(std::round(v * 10.0) / 10.0);
    }
    return m;
}

} // namespace

TEST_CASE("Gutenberg-Richter: 1000 incomplete catalogues per b: coverage, Shi-Bolt against the spread, Mc") {
    // The paper run has about 250 events above Mc; 300 here.
    for (double b_true : {1.0, 2.3}) {
        const double mc_true = -4.0;
        Random rng(b_true > 2 ? 1234 : 99);
        int covered = 0, mc_within = 0, gof_within = 0, runs = 0;
        std::vector<double> b_hat, sigma;
        for (int r = 0; r < 1000; ++r) {
            const std::vector<double> m = incomplete_catalogue(b_true, mc_true, 300, rng);
            const GutenbergRichter g = gutenberg_richter(m, 0.1, 0);
            REQUIRE(g.valid);
            ++runs;
            b_hat.push_back(g.b_mle);
            sigma.push_back(g.b_shi_bolt);
            covered += std::abs(g.b_mle - b_true) <= 2.0 * g.b_shi_bolt ? 1 : 0;
            mc_within += std::abs(g.mc - mc_true) <= 0.1 + 1e-9 ? 1 : 0;
            gof_within += std::abs(g.mc_goodness_of_fit - mc_true) <= 0.1 + 1e-9 ? 1 : 0;
        }
        const double mean_b = std::accumulate(b_hat.begin(), b_hat.end(), 0.0) / runs;
        double var = 0.0;
        for (double v : b_hat)
            var += (v - mean_b) * (v - mean_b);
        const double spread = std::sqrt(var / (runs - 1));
        std::vector<double> sorted_sigma = sigma;
        std::sort(sorted_sigma.begin(), sorted_sigma.end());
        const double median_sigma = sorted_sigma[sorted_sigma.size() / 2];
        const double coverage = static_cast<double>(covered) / runs, mc_rate = static_cast<double>(mc_within) / runs;
        MESSAGE("b = " << b_true << ": mean MLE " << mean_b << ", 2-sigma coverage " << coverage << ", spread "
                       << spread << " vs median Shi-Bolt " << median_sigma << " (ratio " << median_sigma / spread
                       << "), Mc within 0.1 in " << mc_rate << ", goodness-of-fit Mc in "
                       << static_cast<double>(gof_within) / runs);
        CHECK(coverage >= 0.93);
        CHECK(std::abs(median_sigma / spread - 1.0) <= 0.15);
        // Measured: 0.896 (b = 1: the histogram's peak is broad, 1 catalogue in 10
        // misses by 0.2) and 1.0 (b = 2.3).
        CHECK(mc_rate >= (b_true < 2 ? 0.85 : 0.95));
    }
}

TEST_CASE("b(t): a change of b halfway through the catalogue shows in the sliding windows") {
    Random rng(8);
    std::vector<double> t, m;
    for (int k = 0; k < 4000; ++k) {
        const double b = k < 2000 ? 1.0 : 2.0;
        t.push_back(k);
        m.push_back(std::round((-4.05 - std::log10(1.0 - rng.uniform()) / b) * 10.0) / 10.0);
    }
    const BValueSeries s = b_value_series(t, m, 400, 100, 0.1);
    REQUIRE(s.b.size() > 20);
    CHECK(std::abs(s.b.front() - 1.0) < 4 * s.sigma.front() + 0.05);
    CHECK(std::abs(s.b.back() - 2.0) < 4 * s.sigma.back() + 0.1);
    CHECK(s.time.front() < s.time.back());
}

TEST_CASE("Gutenberg-Richter: too few events give no b value") {
    const GutenbergRichter g = gutenberg_richter({-4.0, -3.9, -3.5}, 0.1, 10, 1);
    CHECK(!g.valid);
}

TEST_CASE("Kaiser point: isolated early events do not count, the burst does") {
    std::vector<double> t, e;
    for (int k = 0; k < 3; ++k) {
        t.push_back(1.0 + k);
        e.push_back(1.0);
    } // a few early events
    for (int k = 0; k < 997; ++k) {
        t.push_back(10.0 + 0.01 * k);
        e.push_back(1.0);
    } // the burst at t = 10
    const std::vector<double> st{0.0, 20.0}, strain{0.0, 0.02}, stress{0.0, 2e8};
    const KaiserPoint kp = kaiser_point(t, e, st, strain, stress, 0.01);
    REQUIRE(kp.valid);
    CHECK(kp.time_by_count == doctest::Approx(10.06)); // the 10th event of 1000
    CHECK(kp.strain_by_count == doctest::Approx(0.01006));
    CHECK(kp.stress_by_count == doctest::Approx(1.006e8));
    CHECK(kp.time_by_energy == doctest::Approx(10.06));
    e[0] = 1000.0; // one huge early event moves the energy onset, not the count onset
    const KaiserPoint kp2 = kaiser_point(t, e, st, strain, stress, 0.01);
    CHECK(kp2.time_by_energy == doctest::Approx(1.0));
    CHECK(kp2.time_by_count == doctest::Approx(10.06));
}

TEST_CASE("AE events: far-off coordinates (found by fuzzing) neither overflow the hash nor merge") {
    BreakCatalog c;
    const double far[] = {0.0, 1.1e49, -3e300, 1.1e49 + 1e40, 2e30};
    for (int k = 0; k < 5; ++k) {
        c.time.push_back(1e-7 * k);
        c.x.push_back(0);
        c.y.push_back(0);
        c.z.push_back(far[k]);
        c.energy.push_back(1.0);
        c.mode.push_back(0);
    }
    const EventCatalog e = cluster_breaks(c, {0.01, 1e-6});
    CHECK(e.events.size() == 5); // all more than Lc apart: five events, as brute force says
    const std::vector<std::int64_t> brute = test::events_by_brute_force(c, {0.01, 1e-6});
    CHECK(*std::max_element(brute.begin(), brute.end()) == 4);
}

TEST_CASE("AE pipeline: isolated pairs of breaks make one event each, with eq. 5 of the chosen energy") {
    // 40 events of two breaks each, far apart in space and time: the events are known without clustering
    BreakCatalog c;
    std::vector<double> largest, summed, start;
    Random rng(11);
    for (int e = 0; e < 40; ++e) {
        const double t0 = 1e-3 * e, x0 = 0.01 * e;
        const double e1 = std::pow(10.0, rng.uniform(-6.0, -3.0)), e2 = std::pow(10.0, rng.uniform(-6.0, -3.0));
        for (const double energy : {e1, e2}) {
            c.time.push_back(c.time.size() % 2 ? t0 + 1e-7 : t0);
            c.x.push_back(x0);
            c.y.push_back(c.time.size() % 2 ? 0.0 : 1e-4);
            c.z.push_back(0.0);
            c.energy.push_back(energy);
            c.mode.push_back(0);
            c.i.push_back(static_cast<std::uint32_t>(2 * e));
            c.j.push_back(static_cast<std::uint32_t>(2 * e + 1));
        }
        largest.push_back(std::max(e1, e2));
        summed.push_back(e1 + e2);
        start.push_back(t0);
    }
    const std::vector<double> time{0.0, 0.02, 0.04}, strain{0.0, 0.01, 0.02}, stress{0.0, 5e7, 1e8}, none;
    for (const MagnitudeEnergy m : {MagnitudeEnergy::largest_break, MagnitudeEnergy::event_sum}) {
        const PipelineResult r = run_pipeline(c, LoadingSeries{time, strain, stress, none, none},
                                              PipelineSettings{1e-3, 1e-5, m, 0.1, 0.01});
        REQUIRE(r.events.events.size() == 40);
        REQUIRE(r.magnitudes.size() == 40);
        for (std::size_t e = 0; e < 40; ++e) {
            CHECK(r.events.events[e].start_time == doctest::Approx(start[e]).epsilon(1e-12));
            CHECK(r.events.events[e].break_count == 2);
            // eq. 5, log10 E = 1.5 M + 11.8 (E in erg), from the energy the settings name
            const double joules = m == MagnitudeEnergy::largest_break ? largest[e] : summed[e];
            CHECK(r.magnitudes[e] == doctest::Approx((std::log10(joules * 1e7) - 11.8) / 1.5).epsilon(1e-12));
        }
        CHECK(r.felicity.empty()); // not a cyclic test
        CHECK(r.kaiser.valid);
    }
}

TEST_CASE("Gutenberg-Richter least squares: from Mc to the last magnitude with 10 events") {
    Random rng(23);
    std::vector<double> m;
    for (int k = 0; k < 800; ++k)
        m.push_back(std::round((-5.05 - std::log10(1.0 - rng.uniform()) / 1.7) * 10.0) / 10.0);
    m.insert(m.end(), {-2.0, -1.6, -1.1}); // a sparse top tail
    const GutenbergRichter g = gutenberg_richter(m, 0.1, 0, 1);
    // the range by the rule, counted here from the magnitudes themselves
    double top = -1e9;
    for (int bin = -60; bin <= 0; ++bin) {
        const double centre = 0.1 * bin;
        const auto n = std::count_if(m.begin(), m.end(), [&](double v) { return v >= centre - 0.05 - 1e-9; });
        if (n >= 10)
            top = std::max(top, centre);
    }
    CHECK(g.lsq_from == doctest::Approx(g.mc));
    CHECK(g.lsq_to == doctest::Approx(top));
    // the slope by a second least squares over the same bins
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (int bin = static_cast<int>(std::lround(g.lsq_from * 10)); bin <= static_cast<int>(std::lround(top * 10));
         ++bin) {
        const double centre = 0.1 * bin;
        const double y = std::log10(static_cast<double>(
            std::count_if(m.begin(), m.end(), [&](double v) { return v >= centre - 0.05 - 1e-9; })));
        sx += centre;
        sy += y;
        sxx += centre * centre;
        sxy += centre * y;
        n += 1;
    }
    CHECK(g.b_lsq == doctest::Approx(-(n * sxy - sx * sy) / (n * sxx - sx * sx)).epsilon(1e-12));
    CHECK(std::abs(g.b_lsq - 1.7) < 0.2); // the tail left out, the slope is the catalogue's
}
