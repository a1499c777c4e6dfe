#pragma once
// A laboratory AE catalogue's columns as acquisition systems export them:
// names matched case-insensitively against aliases ("Time(s)", "arrival",
// "X(mm)", "Amp(dB)", "ABS-ENERGY (aJ)", ...), the unit in a header's
// parentheses or brackets converted to SI, and which column the magnitudes
// come from. Every other column is kept as given.
#include "io/csv_reader.hpp"

#include <array>
#include <string>
#include <vector>

namespace aedem {

enum class CatalogueField { time, x, y, z, energy, magnitude, amplitude, strain, stress };
inline constexpr std::size_t catalogue_field_count = 9;

// Where the magnitudes come from; `automatic`: the magnitude column, else the energy, else the amplitude.
enum class MagnitudeSource { automatic, magnitude, energy, amplitude };

struct CatalogueColumn {
    int column = -1;    // in the table, -1: absent
    double scale = 1.0; // SI value = scale x the value given
    std::string unit;   // as the header gave it ("" when none)
    // energies in a system's own units (Vallen's eu): magnitudes from them are relative
    bool relative = false;
};

struct CatalogueLayout {
    std::array<CatalogueColumn, catalogue_field_count> field;
    MagnitudeSource source = MagnitudeSource::magnitude;     // resolved: never `automatic`
    CatalogueField source_field = CatalogueField::magnitude; // the column `source` reads
    std::vector<std::string> kept;                           // the columns read as text only, in header order
    const CatalogueColumn &operator[](CatalogueField f) const { return field[static_cast<std::size_t>(f)]; }
};

// Throws CsvError naming the file, the header line and the column: a column no
// alias matches is kept, but two columns for one field, a unit that is not the
// field's, a missing time or position, or no column to take magnitudes from
// (the error lists the columns found and the names accepted) are refused.
CatalogueLayout map_catalogue_columns(const CsvTable &table, MagnitudeSource source);

// The names accepted for each field and their units, for errors and `docs/ae.md`.
std::string catalogue_names_accepted();
const char *magnitude_source_name(MagnitudeSource s);

} // namespace aedem
