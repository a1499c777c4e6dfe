#pragma once
// The contact laws a kernel is compiled with: the Coulomb contact (or its
// frictionless form) and, optionally, rolling resistance. The kernels take it
// as a template parameter, so a scene without friction or rolling pays for
// neither; the scene's history layout follows from it.
#include "laws/contact_history.hpp"
#include "laws/rolling_resistance.hpp"

#include <cstddef>

namespace aedem {

template <bool Friction, bool Rolling> struct ContactModel {
    static constexpr bool friction = Friction;
    static constexpr bool rolling = Rolling;
    // history columns: the shear spring, then the rolling spring
    static constexpr std::size_t shear_column = 0;
    static constexpr std::size_t rolling_column = shear_spring_columns.size();
    static constexpr std::size_t width = shear_spring_columns.size() + (Rolling ? rolling_spring_columns.size() : 0);
    static constexpr const char *label = Rolling    ? (Friction ? "friction,rolling," : "rolling,")
                                         : Friction ? "friction,"
                                                    : "";
};

} // namespace aedem
