#pragma once
/// \file
/// The one JSON writer of every `--json` (nlohmann-json, private to the I/O library): records
/// as JSON objects from the same field tables (dataset.hpp) the files are written from, so a
/// value has one name, one type and one enumeration's names everywhere. Strict JSON: a
/// non-finite number is `null`, text is escaped (control characters too).
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <slipwalk/io/dataset.hpp>

namespace slipwalk {

/// A JSON value whose objects keep their keys in the order they were set.
using Json = nlohmann::ordered_json;

/// `v` kept to `digits` significant digits (17: unchanged); non-finite as JSON's null.
Json json_number(double v, int digits = 17);

/// The JSON value of a field's value `v`: a number (an integer for an integer field), true or
/// false for a yes/no, an enumeration's name; a discarded value (left out) for an enumeration's
/// `none`, which means "not applicable".
Json json_value(FieldType type, const FlagSet* flags, double v, int digits);

/// Sets in `out` each of `fields` of `record` that the JSON shows, at its JSON pointer
/// (Field::json), with `extra_size` values where it has an extra dimension.
template <class Record, std::size_t N>
void add_json(Json& out, const Record& record, const std::array<Field<Record>, N>& fields,
              int extra_size = 0) {
  for (const Field<Record>& f : fields) {
    if (f.json && *f.json == '\0') continue;
    const std::string pointer = f.json ? f.json : std::string("/") + f.name + (f.extra ? "/#" : "");
    const FlagSet flags = f.flags ? f.flags() : FlagSet{};
    const int width = f.extra ? extra_size : 1;
    for (int i = 0; i < width; ++i) {
      Json v = json_value(f.type, f.flags ? &flags : nullptr, f.value(record, i), f.json_digits);
      if (v.is_discarded()) continue;
      // Concatenated, not std::string::replace, which GCC 12 at -O3 misreads as an overlapping copy.
      const std::size_t hash = pointer.find('#');
      const std::string at = hash == std::string::npos
                                 ? pointer
                                 : pointer.substr(0, hash) + std::to_string(i) + pointer.substr(hash + 1);
      out[Json::json_pointer(at)] = std::move(v);
    }
  }
}

/// {"name": [record, record, ...], ...}: a record a line, the lists in the order given, with a
/// space after each colon and comma (as `"stable": true`, for a reader's grep).
std::string json_document(const std::vector<std::pair<std::string, std::vector<Json>>>& lists);

} // namespace slipwalk
