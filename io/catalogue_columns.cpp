#include "io/catalogue_columns.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <initializer_list>
#include <utility>

namespace aedem {

namespace {

struct Unit {
    const char *name; // lower case
    double scale;
    bool relative = false;
};

struct FieldRule {
    CatalogueField field;
    const char *name;                            // the canonical column name
    std::initializer_list<const char *> aliases; // lower case, without spaces, '_', '-' or '.'
    std::initializer_list<Unit> units;           // the first is the one assumed without a unit
};

const std::initializer_list<Unit> lengths{{"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}};

const FieldRule rules[catalogue_field_count] = {
    {CatalogueField::time,
     "time",
     {"time", "t", "arrival", "arrivaltime", "hittime", "eventtime", "timeofevent", "abstime", "timestamp"},
     {{"s", 1.0}, {"sec", 1.0}, {"ms", 1e-3}, {"us", 1e-6}, {"ns", 1e-9}}},
    {CatalogueField::x, "x", {"x", "xpos", "xposition", "locx", "eventx", "xloc", "xcoord"}, lengths},
    {CatalogueField::y, "y", {"y", "ypos", "yposition", "locy", "eventy", "yloc", "ycoord"}, lengths},
    {CatalogueField::z, "z", {"z", "zpos", "zposition", "locz", "eventz", "zloc", "zcoord"}, lengths},
    {CatalogueField::energy,
     "energy",
     {"energy", "e", "ener", "absenergy", "absoluteenergy", "abse"},
     {{"j", 1.0},
      {"mj", 1e-3},
      {"uj", 1e-6},
      {"nj", 1e-9},
      {"pj", 1e-12},
      {"fj", 1e-15},
      {"aj", 1e-18},
      {"eu", 1.0, true}}},
    {CatalogueField::magnitude, "magnitude", {"magnitude", "mag", "m", "mw", "ml", "me"}, {{"", 1.0}}},
    {CatalogueField::amplitude,
     "amplitude",
     {"amplitude", "amp", "a", "ampl", "peakamplitude", "amplitudedb", "ampdb"},
     {{"db", 1.0}, {"dbae", 1.0}}},
    {CatalogueField::strain,
     "strain",
     {"strain", "axialstrain", "eps", "epsilon"},
     {{"1", 1.0}, {"%", 1e-2}, {"ue", 1e-6}, {"ustrain", 1e-6}, {"microstrain", 1e-6}}},
    {CatalogueField::stress,
     "stress",
     {"stress", "axialstress", "sigma", "sigma1"},
     {{"pa", 1.0}, {"kpa", 1e3}, {"mpa", 1e6}, {"gpa", 1e9}}},
};

// "ABS-ENERGY (aJ)" -> {"absenergy", "aj"}; "Time [us]" -> {"time", "us"}; "µs" and "μs" -> "us".
std::pair<std::string, std::string> name_and_unit(const std::string &header) {
    std::string base = header, unit;
    const std::size_t open = header.find_last_of("([");
    if (open != std::string::npos && (header.back() == ')' || header.back() == ']')) {
        unit = header.substr(open + 1, header.size() - open - 2);
        base = header.substr(0, open);
    }
    std::string name;
    for (char c : base)
        if (!std::isspace(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.')
            name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    std::string u;
    for (std::size_t k = 0; k < unit.size(); ++k) {
        const unsigned char c = static_cast<unsigned char>(unit[k]);
        if (std::isspace(c))
            continue;
        // the micro sign (U+00B5, C2 B5) and the Greek mu (U+03BC, CE BC) as "u"
        if ((c == 0xC2 || c == 0xCE) && k + 1 < unit.size() &&
            (static_cast<unsigned char>(unit[k + 1]) == 0xB5 || static_cast<unsigned char>(unit[k + 1]) == 0xBC)) {
            u += 'u';
            ++k;
            continue;
        }
        u += static_cast<char>(std::tolower(c));
    }
    return {name, u};
}

std::string units_of(const FieldRule &r) {
    std::string s;
    for (const Unit &u : r.units)
        s += fmt::format("{}{}", s.empty() ? "" : ", ", *u.name ? u.name : "none");
    return s;
}

} // namespace

const char *magnitude_source_name(MagnitudeSource s) {
    switch (s) {
    case MagnitudeSource::automatic:
        return "automatic";
    case MagnitudeSource::magnitude:
        return "magnitude";
    case MagnitudeSource::energy:
        return "energy";
    case MagnitudeSource::amplitude:
        return "amplitude";
    }
    return "?";
}

std::string catalogue_names_accepted() {
    std::string s;
    for (const FieldRule &r : rules) {
        std::string names;
        for (const char *a : r.aliases)
            names += fmt::format("{}{}", names.empty() ? "" : "|", a);
        s += fmt::format("\n  {:<10} {} (units: {})", r.name, names, units_of(r));
    }
    return s;
}

CatalogueLayout map_catalogue_columns(const CsvTable &t, MagnitudeSource source) {
    CatalogueLayout layout;
    const std::string where = fmt::format("{}:{}", t.path, t.header_line);
    for (std::size_t c = 0; c < t.header.size(); ++c) {
        // (not a structured binding: clang 14 does not let the lambda below capture one)
        const std::pair<std::string, std::string> parsed = name_and_unit(t.header[c]);
        const std::string &name = parsed.first, &unit = parsed.second;
        const FieldRule *rule = nullptr;
        for (const FieldRule &r : rules)
            if (std::find_if(r.aliases.begin(), r.aliases.end(), [&](const char *a) { return name == a; }) !=
                r.aliases.end())
                rule = &r;
        if (!rule) {
            layout.kept.push_back(t.header[c]);
            continue;
        }
        CatalogueColumn &col = layout.field[static_cast<std::size_t>(rule->field)];
        if (col.column >= 0)
            throw CsvError(fmt::format("{}: columns '{}' and '{}' both give the {}: keep one", where,
                                       t.header[static_cast<std::size_t>(col.column)], t.header[c], rule->name));
        const Unit *found = nullptr;
        for (const Unit &u : rule->units)
            if (unit == u.name || (unit.empty() && &u == rule->units.begin()))
                found = &u;
        if (!found)
            throw CsvError(fmt::format("{}: column '{}': '{}' is not a unit of the {} (accepted: {})", where,
                                       t.header[c], unit, rule->name, units_of(*rule)));
        col.column = static_cast<int>(c);
        col.scale = found->scale;
        col.unit = unit;
        col.relative = found->relative;
    }
    std::string found_names;
    for (const std::string &h : t.header)
        found_names += fmt::format("{}'{}'", found_names.empty() ? "" : ", ", h);
    for (CatalogueField f : {CatalogueField::time, CatalogueField::x, CatalogueField::y, CatalogueField::z})
        if (layout[f].column < 0)
            throw CsvError(fmt::format("{}: missing column '{}' (found {}); the names accepted:{}", where,
                                       rules[static_cast<std::size_t>(f)].name, found_names,
                                       catalogue_names_accepted()));
    const auto has = [&](CatalogueField f) { return layout[f].column >= 0; };
    if (source == MagnitudeSource::automatic)
        source = has(CatalogueField::magnitude) ? MagnitudeSource::magnitude
                 : has(CatalogueField::energy)  ? MagnitudeSource::energy
                                                : MagnitudeSource::amplitude;
    const CatalogueField wanted = source == MagnitudeSource::magnitude ? CatalogueField::magnitude
                                  : source == MagnitudeSource::energy  ? CatalogueField::energy
                                                                       : CatalogueField::amplitude;
    if (!has(wanted))
        throw CsvError(fmt::format("{}: no column for the magnitudes: give 'energy' (J, aJ, ...), 'magnitude' or "
                                   "'amplitude' (dB, with M = A / 20) (found {}); the names accepted:{}",
                                   where, found_names, catalogue_names_accepted()));
    layout.source = source;
    layout.source_field = wanted;
    // a magnitude-like column not used is kept as given (an energy beside the magnitudes cross-checks them)
    for (CatalogueField f : {CatalogueField::energy, CatalogueField::magnitude, CatalogueField::amplitude}) {
        const bool used = f == wanted || (f == CatalogueField::energy && source == MagnitudeSource::magnitude);
        if (used || !has(f))
            continue;
        const std::string &h = t.header[static_cast<std::size_t>(layout[f].column)];
        const auto at = std::find_if(layout.kept.begin(), layout.kept.end(),
                                     [&](const std::string &k) { return t.column(k) > t.column(h); });
        layout.kept.insert(at, h);
        layout.field[static_cast<std::size_t>(f)].column = -1;
    }
    return layout;
}

} // namespace aedem
