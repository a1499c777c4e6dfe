#include "io/results_file.hpp"

// The columns of the in-run recorders that follow breaks and bonds: kinetic
// watches, moment-tensor sources, softening onsets.
namespace aedem {

void ResultsFile::open_moment_columns() {
    const std::string g = "/events/sources/";
    column(m_first_, g + "first_break", "1");
    column(m_count_, g + "break_count", "1");
    column(m_rows_, g + "breaks", "1");
    column(m_tensor_, g + "moment_tensor", "N m", {6});
    column(m_m0_, g + "m0", "N m");
    column(m_time_, g + "peak_time", "s");
    column(m_particles_, g + "particles", "1");
    if (reopen_)
        return;
    file_.set_attribute(g + "moment_tensor", "components", "xx, yy, zz, xy, xz, yz");
    file_.set_attribute(g + "moment_tensor", "definition",
                        "Hazzard & Young (2002): the change since joining of every bond and contact force the "
                        "source's particles exert on particles outside, times its arm from the centre of the break "
                        "the particle joined by, summed and symmetrised; the tensor of the largest scalar moment "
                        "over the source (rows in the order the sources ended)");
    file_.set_attribute(g + "breaks", "meaning",
                        "break-log rows of the sources in turn, break_count of them each, ascending within a source");
}

void ResultsFile::append_kinetic(const std::vector<ae::KineticResult> &done) {
    for (const ae::KineticResult &r : done) {
        k_row_.append(static_cast<std::int64_t>(r.break_row));
        k_energy_.append(r.energy);
    }
}

void ResultsFile::append_moments(const std::vector<ae::MomentResult> &done) {
    for (const ae::MomentResult &r : done) {
        m_first_.append(static_cast<std::int64_t>(r.rows.front()));
        m_count_.append(static_cast<std::int64_t>(r.rows.size()));
        for (std::uint64_t row : r.rows)
            m_rows_.append(static_cast<std::int64_t>(row));
        m_tensor_.append(r.tensor.data(), 1);
        m_m0_.append(r.m0);
        m_time_.append(r.peak_time);
        m_particles_.append(r.particles);
    }
}

void ResultsFile::open_softening_columns() {
    const std::string g = "/events/softening/";
    column(so_step_, g + "step", "1");
    column(so_time_, g + "time", "s");
    column(so_bond_, g + "bond", "1");
    column(so_i_, g + "particle_i", "1");
    column(so_j_, g + "particle_j", "1");
    column(so_x_, g + "x", "m");
    column(so_y_, g + "y", "m");
    column(so_z_, g + "z", "m");
    if (reopen_)
        return;
    file_.set_attribute(g + "time", "meaning",
                        "the step a bond's loading ratio first passed 1 (its strength): it then sheds most of its "
                        "energy, which is when it radiates; rows by step, then bond id. A bond that passes 1 and "
                        "alpha in one step has no row (its break is its only record)");
    file_.set_attribute(g + "x", "meaning", "midpoint of the bond's particle centres at its onset");
}

void ResultsFile::append_softening(const std::vector<SofteningOnset> &onsets) {
    for (const SofteningOnset &o : onsets) {
        so_step_.append(o.step);
        so_time_.append(o.time);
        so_bond_.append(o.bond);
        so_i_.append(o.i);
        so_j_.append(o.j);
        so_x_.append(o.x.x);
        so_y_.append(o.x.y);
        so_z_.append(o.x.z);
    }
}

} // namespace aedem
