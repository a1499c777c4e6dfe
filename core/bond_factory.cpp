#include "core/bond_factory.hpp"

#include "core/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace aedem {

double draw_positive_strength(Random &rng, double mean, double sd) {
    for (int attempt = 0; attempt < 1000; ++attempt) {
        const double v = rng.normal(mean, sd);
        if (v > 0.0)
            return v;
    }
    return mean > 0.0 ? mean : 1.0; // unreachable for sane input; the case table rejects mean <= 0
}

void add_bond(Scene &s, std::uint32_t a, std::uint32_t b, const BondRecipe &recipe, double tensile_strength,
              double shear_strength) {
    const ParticleStore &p = s.particles;
    BondStore &bd = s.bonds;
    const BondStiffness k = bond_stiffness(s.material, recipe.radius_ratio, p.radius[a], p.radius[b]);
    const std::size_t n = bd.size();
    bd.resize(n + 1);
    bd.i[n] = a;
    bd.j[n] = b;
    bd.id[n] = static_cast<std::uint32_t>(n);
    bd.rest_distance[n] = norm(p.position(b) - p.position(a));
    bd.disk_radius[n] = k.disk_radius;
    bd.kn[n] = k.kn;
    bd.ks[n] = k.ks;
    bd.k_twist[n] = k.k_twist;
    bd.k_bend[n] = k.k_bend;
    bd.tensile_strength[n] = tensile_strength;
    bd.shear_strength[n] = shear_strength;
    bd.fn[n] = bd.fsx[n] = bd.fsy[n] = bd.fsz[n] = 0.0;
    bd.mn[n] = bd.msx[n] = bd.msy[n] = bd.msz[n] = 0.0;
    bd.kappa[n] = 0.0;
}

std::size_t bond_touching_pairs(Scene &s, double gap_ratio, const BondRecipe &recipe, Random &rng) {
    const ParticleStore &p = s.particles;
    double r_max = 0.0;
    for (double r : p.radius)
        r_max = std::max(r_max, r);
    CellGrid grid;
    const double margin = gap_ratio * 2.0 * r_max;
    grid.build(p, 2.0 * r_max + margin);
    PairList pairs;
    grid.find_pairs(p, margin, pairs);
    std::size_t made = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        const std::uint32_t a = pairs.i[k], b = pairs.j[k];
        const double gap = norm(p.position(b) - p.position(a)) - p.radius[a] - p.radius[b];
        if (gap > gap_ratio * (p.radius[a] + p.radius[b]))
            continue;
        const double t = draw_positive_strength(rng, recipe.tensile_mean, recipe.tensile_sd);
        const double sh = draw_positive_strength(rng, recipe.shear_mean, recipe.shear_sd);
        add_bond(s, a, b, recipe, t, sh);
        ++made;
    }
    return made;
}

std::size_t bond_pairs(Scene &s, const std::vector<std::pair<std::uint32_t, std::uint32_t>> &pairs,
                       const BondRecipe &recipe, Random &rng) {
    for (const auto &[a, b] : pairs) {
        const double t = draw_positive_strength(rng, recipe.tensile_mean, recipe.tensile_sd);
        const double sh = draw_positive_strength(rng, recipe.shear_mean, recipe.shear_sd);
        add_bond(s, a, b, recipe, t, sh);
    }
    return pairs.size();
}

void finish_bonds(Scene &s) {
    s.breaks.reserve(s.bonds.size());
}

void rest_contacts_at_bonds(Scene &s) {
    const ParticleStore &p = s.particles;
    const BondStore &bd = s.bonds;
    std::vector<std::pair<std::uint64_t, double>> rows;
    rows.reserve(bd.size());
    BondedRest &rest = s.bonded_rest;
    rest.key.clear();
    rest.distance.clear();
    rest.max_gap = 0.0;
    for (std::size_t b = 0; b < bd.size(); ++b) {
        const std::uint32_t a = bd.i[b], c = bd.j[b];
        rows.emplace_back(BondedRest::key_of(p.id[a], p.id[c]), bd.rest_distance[b]);
        rest.max_gap = std::max(rest.max_gap, bd.rest_distance[b] - (p.radius[a] + p.radius[c]));
    }
    std::sort(rows.begin(), rows.end());
    for (const auto &[k, d] : rows) {
        rest.key.push_back(k);
        rest.distance.push_back(d);
    }
    set_reach(s.contacts, p, rest);
}

void keep_bonded_faces(Scene &s) {
    const ParticleStore &p = s.particles;
    std::vector<std::uint64_t> &keys = s.bonded_rest.face_key;
    keys.clear();
    keys.reserve(s.bonds.size());
    for (std::size_t b = 0; b < s.bonds.size(); ++b)
        keys.push_back(BondedRest::key_of(p.id[s.bonds.i[b]], p.id[s.bonds.j[b]]));
    std::sort(keys.begin(), keys.end());
    set_reach(s.contacts, p, s.bonded_rest);
}

} // namespace aedem
