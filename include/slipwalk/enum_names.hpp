#pragma once
/// \file
/// An enumeration's names, written once: a table of (value, name) rows that C++ code, the files'
/// CF flags (`flag_values`, `flag_meanings`) and the JSON all read. A name is the spelling users'
/// scripts see in files, so the enumerator itself carries that spelling too.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <utility>

namespace slipwalk {

template <class Enum, std::size_t N>
struct EnumNames {
  std::array<std::pair<Enum, std::string_view>, N> rows; ///< in value order

  /// The name of `e`; "unknown" for a value outside the table.
  constexpr std::string_view operator()(Enum e) const {
    for (const auto& [value, name] : rows) {
      if (value == e) return name;
    }
    return "unknown";
  }

  /// The value called `name`, if there is one.
  constexpr std::optional<Enum> parse(std::string_view name) const {
    for (const auto& [value, row_name] : rows) {
      if (row_name == name) return value;
    }
    return std::nullopt;
  }

  /// Every value, in the table's order.
  constexpr std::array<Enum, N> values() const {
    std::array<Enum, N> v{};
    for (std::size_t i = 0; i < N; ++i) v[i] = rows[i].first;
    return v;
  }
};

} // namespace slipwalk
