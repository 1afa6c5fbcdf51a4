#include "json.hpp"

#include <algorithm>
#include <sstream>

namespace slipwalk {

Json json_number(double v, int digits) {
  if (!std::isfinite(v)) return nullptr;
  if (digits >= 17) return v;
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, v);
  return std::strtod(text, nullptr);
}

Json json_value(FieldType type, const FlagSet* flags, double v, int digits) {
  if (flags) {
    if (flags->values == std::vector<std::int8_t>{0, 1}) return v != 0.0;
    const auto at = std::find(flags->values.begin(), flags->values.end(), static_cast<std::int8_t>(v));
    std::istringstream words(flags->meanings);
    std::string name;
    for (auto i = flags->values.begin(); i <= at && i != flags->values.end(); ++i) words >> name;
    if (at == flags->values.end()) return static_cast<std::int64_t>(v);
    if (name == "none") return Json::value_t::discarded;
    return name;
  }
  if (type == FieldType::float64) return json_number(v, digits);
  return static_cast<std::int64_t>(v);
}

namespace {

/// Appends `j` to `out`, with a space after each colon and comma.
void append(std::string& out, const Json& j) {
  if (j.is_object()) {
    out += '{';
    const char* separator = "";
    for (const auto& [key, value] : j.items()) {
      out += separator;
      out += Json(key).dump() + ": ";
      append(out, value);
      separator = ", ";
    }
    out += '}';
  } else if (j.is_array()) {
    out += '[';
    const char* separator = "";
    for (const Json& value : j) {
      out += separator;
      append(out, value);
      separator = ", ";
    }
    out += ']';
  } else {
    out += j.dump(-1, ' ', false, Json::error_handler_t::replace);
  }
}

} // namespace

std::string json_document(const std::vector<std::pair<std::string, std::vector<Json>>>& lists) {
  std::string out = "{";
  for (std::size_t l = 0; l < lists.size(); ++l) {
    const auto& [name, records] = lists[l];
    out += l ? ",\n" : "";
    out += Json(name).dump() + ": [";
    for (std::size_t i = 0; i < records.size(); ++i) {
      out += i ? ",\n  " : "\n  ";
      append(out, records[i]);
    }
    out += records.empty() ? "]" : "\n]";
  }
  return out + "}\n";
}

} // namespace slipwalk
