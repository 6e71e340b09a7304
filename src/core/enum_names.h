// One name table per enum. Each enum that users spell (scene keys, flags, the viewer's menus)
// declares beside itself a table of EnumName and a `names_of` that returns it; to_string,
// parsing, "expected one of ..." and the command line's validators are all derived from that
// table, so that a name is written once.
//
//   enum class Fruit { Apple, Pear };
//   inline constexpr EnumName<Fruit> fruit_names[] = {{"apple", Fruit::Apple}, {"pear",
//   Fruit::Pear}}; constexpr EnumTable<Fruit> names_of(Fruit) { return fruit_names; }
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace illum {

template <class E>
struct EnumName {
    std::string_view name;
    E value;
};

template <class E>
using EnumTable = std::span<const EnumName<E>>;

/// An enum with a name table, found by argument-dependent lookup of `names_of(E)`.
template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
    { names_of(e) } -> std::convertible_to<EnumTable<E>>;
};

template <NamedEnum E>
constexpr EnumTable<E> enum_table() {
    return names_of(E{});
}

/// The value's name; "?" for a value outside the table (a cast from a bad integer).
template <NamedEnum E>
constexpr std::string_view enum_name(E value) {
    for (const EnumName<E>& n : enum_table<E>()) {
        if (n.value == value) return n.name;
    }
    return "?";
}

/// The value named `name` (exactly: names are case-sensitive), or nullopt.
template <NamedEnum E>
constexpr std::optional<E> parse_enum(std::string_view name) {
    for (const EnumName<E>& n : enum_table<E>()) {
        if (n.name == name) return n.value;
    }
    return std::nullopt;
}

/// Every name, in table order.
template <NamedEnum E>
std::vector<std::string_view> enum_names() {
    std::vector<std::string_view> out;
    for (const EnumName<E>& n : enum_table<E>()) out.push_back(n.name);
    return out;
}

/// The names joined for messages: "flat, gouraud, phong".
template <NamedEnum E>
std::string enum_choices(std::string_view separator = ", ") {
    std::string out;
    for (const EnumName<E>& n : enum_table<E>()) {
        if (!out.empty()) out += separator;
        out += n.name;
    }
    return out;
}

}  // namespace illum
