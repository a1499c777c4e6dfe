#pragma once
// The contact laws a kernel is compiled with: the Coulomb contact (or its
// frictionless form) and the active contact add-ons (laws/contact_addons.hpp).
// The kernels take it as a template parameter, so a scene without friction or
// an add-on pays for neither; the scene's history layout follows from it.
#include "laws/contact_addons.hpp"

#include <bit>
#include <cstddef>
#include <string>

namespace aedem {

template <bool Friction, AddOnMask Addons> struct ContactModel {
    static constexpr bool friction = Friction;
    static constexpr AddOnMask addons = Addons;
    static constexpr bool any_addon = Addons != 0;
    template <std::size_t I> static constexpr bool has = addon_active(Addons, I);
    // history columns: the shear spring, then each active add-on's
    static constexpr std::size_t shear_column = 0;
    // the active add-ons numbered in order: slot k's columns are the shear spring's + 3k .. + 3k + 2
    static constexpr std::size_t addon_slots = static_cast<std::size_t>(std::popcount(Addons));
    template <std::size_t I> static constexpr std::size_t slot = addon_slot(Addons, I);
    static constexpr std::size_t width = shear_spring_columns.size() + 3 * addon_slots;
    static std::string label() {
        std::string s = Friction ? "friction," : "";
        each_addon([&](auto i) {
            if (has<i.value>)
                s += std::string(ContactAddOn<i.value>::name) + ",";
        });
        return s;
    }
};

} // namespace aedem
