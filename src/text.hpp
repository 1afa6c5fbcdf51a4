#pragma once
/// \file
/// printf-style text for the apps' tables and JSON, private to the I/O library.
#include <complex>
#include <cstdio>
#include <string>

namespace slipwalk {

/// `pattern` filled with `values` by snprintf; a line of a table or a JSON record (at most 511
/// characters: longer text is cut).
std::string format(const char* pattern, auto... values) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, pattern, values...);
  return buffer;
}

/// An eigenvalue in a table's column: "re+imi", 6 decimals each.
inline std::string complex_text(std::complex<double> z) { return format("%9.6f%+9.6fi", z.real(), z.imag()); }

} // namespace slipwalk
