#pragma once
// The per-contact history the contact laws keep between steps, declared once
// as named columns. The stores (core/contacts.hpp) hold one array per column;
// the Morton reorder, the Verlet carry-over, checkpoints, results and MPI
// records walk the declared columns instead of naming them. Every column is a
// component of a vector acting on the pair's second sphere, so every column
// flips sign when the pair's ends swap.
#include <array>
#include <string_view>

namespace aedem {

struct HistoryColumn {
    std::string_view name; // the dataset and record name
    std::string_view unit;
};

// The Coulomb contact's tangential spring force on B (laws/contact_law.hpp).
// Every contact store starts with it.
inline constexpr std::array<HistoryColumn, 3> shear_spring_columns{{{"fsx", "N"}, {"fsy", "N"}, {"fsz", "N"}}};

} // namespace aedem
