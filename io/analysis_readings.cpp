#include "io/analysis_parts.hpp"

#include <cmath>

namespace aedem::analysis {

void analyse_magnitude_readings(H5File &f, AnalysisSummary &a, const ae::EventCatalog &events, double bin_width) {
    a.readings.clear();
    for (const ae::MagnitudeEnergy m : {ae::MagnitudeEnergy::largest_break, ae::MagnitudeEnergy::event_sum}) {
        std::vector<double> mags;
        for (const ae::AeEvent &e : events.events)
            mags.push_back(ae::magnitude_from_energy(ae::magnitude_energy(e, m)));
        // the case's own reading was fitted already (its bootstrap included): the same numbers
        a.readings.push_back({m == ae::MagnitudeEnergy::largest_break ? "largest_break" : "event_sum",
                              ae::magnitude_energy_definition(m),
                              m == a.magnitude_energy ? a.gr : ae::gutenberg_richter(mags, bin_width)});
    }
    if (a.kinetic)
        a.readings.push_back({"kinetic",
                              "Hazzard & Young (2000): eq. 5 of the largest kinetic-energy rise around the event's "
                              "breaks",
                              a.gr_kinetic});
    if (a.moment_tensors)
        a.readings.push_back(
            {"moment", "Hanks-Kanamori Mw of the event's moment tensor (dynamic when recorded)", a.gr_mw});
    std::vector<std::string> names, definitions;
    std::vector<double> b_lsq, from, to, b_mle, sigma, low, high, mc, mc_fit;
    std::vector<std::int64_t> above;
    std::vector<std::uint8_t> valid;
    for (const AnalysisSummary::Reading &r : a.readings) {
        names.push_back(r.name);
        definitions.push_back(r.definition);
        b_lsq.push_back(r.gr.b_lsq);
        from.push_back(r.gr.lsq_from);
        to.push_back(r.gr.lsq_to);
        b_mle.push_back(r.gr.b_mle);
        sigma.push_back(r.gr.b_shi_bolt);
        low.push_back(r.gr.b_bootstrap_low);
        high.push_back(r.gr.b_bootstrap_high);
        mc.push_back(r.gr.mc);
        mc_fit.push_back(r.gr.mc_goodness_of_fit);
        above.push_back(r.gr.events_above_mc);
        valid.push_back(r.gr.valid ? 1 : 0);
    }
    const std::string g = "/analysis/magnitude_readings/";
    f.remove("/analysis/magnitude_readings");
    f.write_text_list(g + "reading", names);
    f.write_text_list(g + "definition", definitions);
    f.write_array(g + "b_lsq", b_lsq, "1");
    f.write_array(g + "lsq_from", from, "1");
    f.write_array(g + "lsq_to", to, "1");
    f.write_array(g + "b_mle", b_mle, "1");
    f.write_array(g + "b_shi_bolt", sigma, "1");
    f.write_array(g + "b_bootstrap_low", low, "1");
    f.write_array(g + "b_bootstrap_high", high, "1");
    f.write_array(g + "mc", mc, "1");
    f.write_array(g + "mc_goodness_of_fit", mc_fit, "1");
    f.write_array(g + "events_above_mc", above, "1");
    f.write_array(g + "valid", valid, "1");
    f.set_attribute(g + "b_lsq", "rule",
                    "least squares of lg N(>= M) on M from mc (maximum curvature + 0.2, the MLE's) to the largest "
                    "magnitude with N >= 10, three bins at least (else NaN)");
    f.set_attribute(g + "b_mle", "rule",
                    "Aki-Utsu with the binning correction above Mc = maximum curvature + 0.2; Shi-Bolt 1 sigma; "
                    "bootstrap 95 %");
}

} // namespace aedem::analysis
