#pragma once
// The contact add-ons (laws/contact_addon.hpp says what one declares), in the
// order their history columns follow the shear spring's, their moments are
// added and their losses are listed. A new add-on: its header, included and
// named here.
#include "laws/rolling_resistance.hpp"
#include "laws/twisting_resistance.hpp"

#include <bit>
#include <cstdint>
#include <tuple>
#include <type_traits>
#include <utility>

namespace aedem {

template <class... A> struct AddOnList {
    static constexpr std::size_t size = sizeof...(A);
    template <std::size_t I> using at = std::tuple_element_t<I, std::tuple<A...>>;
    using Materials = std::tuple<typename A::Material...>;
};

using ContactAddOns = AddOnList<RollingResistance, TwistingResistance>;

inline constexpr std::size_t addon_count = ContactAddOns::size;
template <std::size_t I> using ContactAddOn = ContactAddOns::at<I>;
// Every add-on's parameters, in the list's order.
using AddOnMaterials = ContactAddOns::Materials;
// Bit I: add-on I is active.
using AddOnMask = std::uint32_t;
static_assert(addon_count < 32);

// The place of add-on A in the list.
template <class A, class L> struct AddOnIndex;
template <class A, class... B> struct AddOnIndex<A, AddOnList<B...>> {
    static constexpr std::size_t value = [] {
        constexpr bool same[] = {std::is_same_v<A, B>...};
        for (std::size_t i = 0; i < sizeof...(B); ++i)
            if (same[i])
                return i;
        return sizeof...(B);
    }();
    static_assert(value < sizeof...(B), "not a listed contact add-on");
};
template <class A> inline constexpr std::size_t addon_index = AddOnIndex<A, ContactAddOns>::value;

// f(std::integral_constant<std::size_t, I>) for every add-on, in order.
template <class F> AEDEM_INLINE constexpr void each_addon(F &&f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) AEDEM_INLINE_LAMBDA {
        (f(std::integral_constant<std::size_t, I>{}), ...);
    }
    (std::make_index_sequence<addon_count>{});
}

inline AddOnMask active_addons(const AddOnMaterials &m) {
    AddOnMask mask = 0;
    each_addon([&](auto i) {
        if (std::get<i.value>(m).active())
            mask |= AddOnMask{1} << i.value;
    });
    return mask;
}

constexpr bool addon_active(AddOnMask mask, std::size_t i) {
    return ((mask >> i) & 1u) != 0;
}

// Add-on i's place among `mask`'s active add-ons: the stores and the kernels'
// buffers hold only theirs, in the list's order.
constexpr std::size_t addon_slot(AddOnMask mask, std::size_t i) {
    return static_cast<std::size_t>(std::popcount(mask & ((AddOnMask{1} << i) - 1)));
}

// The first history column of add-on i in a contact store with `mask`'s add-ons (the shear spring's come first).
constexpr std::size_t addon_column(AddOnMask mask, std::size_t i) {
    return shear_spring_columns.size() + 3 * addon_slot(mask, i);
}

// The stiffness the active add-ons add to a contact whose effective radius is r_eff.
inline AddOnStiffness addon_stiffness(const AddOnMaterials &m, double ks, double r_eff) {
    AddOnStiffness total;
    each_addon([&](auto i) {
        const auto &material = std::get<i.value>(m);
        if (material.active()) {
            const AddOnStiffness k = ContactAddOn<i.value>::stiffness(material, ks, r_eff);
            total.twist += k.twist;
            total.bend += k.bend;
        }
    });
    return total;
}

} // namespace aedem
