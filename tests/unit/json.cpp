// The JSON writer of every --json (src/json.hpp) and the enumerations' name tables it and the
// files read.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include <slipwalk/bifurcations.hpp>
#include <slipwalk/outcomes.hpp>

#include "json.hpp"

namespace {

using namespace slipwalk;

struct Sample {
  double value = 0.0;
  std::array<double, 2> pair{};
  bool yes = false;
  EndReason reason = EndReason::none;
};

constexpr std::array<Field<Sample>, 5> kSampleFields{{
    {"value", "m", "a value", FieldType::float64, [](const Sample& s, int) { return s.value; },
     [](Sample& s, int, double v) { s.value = v; }},
    {"rounded", "m", "the value to 3 digits", FieldType::float64,
     [](const Sample& s, int) { return s.value; }, [](Sample& s, int, double v) { s.value = v; }, nullptr,
     nullptr, nullptr, 3},
    {"pair", "m", "a value a leg", FieldType::float64, [](const Sample& s, int i) { return s.pair[i]; },
     [](Sample& s, int i, double v) { s.pair[i] = v; }, "leg", nullptr, "/legs/#/x"},
    {"yes", "", "a yes/no", FieldType::int8, [](const Sample& s, int) { return double(s.yes); },
     [](Sample& s, int, double v) { s.yes = v != 0.0; }, nullptr, [] { return yes_no("no", "yes"); }},
    {"reason", "", "an enumeration", FieldType::int8, [](const Sample& s, int) { return double(s.reason); },
     [](Sample& s, int, double v) { s.reason = EndReason(int(v)); }, nullptr,
     [] { return flag_set(kEndReasonNames); }},
}};

template <class Enum, std::size_t N>
void check_round_trip(const EnumNames<Enum, N>& names) {
  for (const auto& [value, name] : names.rows) {
    CHECK(names(value) == name);
    REQUIRE(names.parse(name).has_value());
    CHECK(*names.parse(name) == value);
  }
  CHECK_FALSE(names.parse("no such name").has_value());
}

} // namespace

TEST_CASE("A record's JSON follows its field table: null for non-finite, names for enumerations", "[json]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Sample s{0.123456789, {nan, -std::numeric_limits<double>::infinity()}, true, EndReason::closes};
  Json j;
  add_json(j, s, kSampleFields, 2);
  CHECK(j["value"].get<double>() == 0.123456789);
  CHECK(j["rounded"].get<double>() == 0.123);
  CHECK(j["legs"][0]["x"].is_null());
  CHECK(j["legs"][1]["x"].is_null());
  CHECK(j["yes"] == true);
  CHECK(j["reason"] == "closes");
  // An enumeration's none means "not applicable": it is left out.
  Json none;
  add_json(none, Sample{}, kSampleFields, 2);
  CHECK_FALSE(none.contains("reason"));
  CHECK(none["yes"] == false);

  // The document is strict JSON: NaN never appears, and it parses back as it was made.
  const std::string text = json_document({{"samples", {j, none}}});
  CHECK(text.find("nan") == std::string::npos);
  CHECK(text.find("NaN") == std::string::npos);
  const Json back = Json::parse(text);
  CHECK(back["samples"][0] == j);
  CHECK(back["samples"][1] == none);
}

TEST_CASE("JSON text escapes quotes, backslashes and control characters", "[json]") {
  Json j;
  j["reason"] = std::string("a \"quoted\" \\ word,\ta tab,\nnewline and \x01");
  const std::string text = json_document({{"records", {j}}});
  CHECK(text.find('\t') == std::string::npos);
  CHECK(text.find('\x01') == std::string::npos);
  CHECK(text.find("\\u0001") != std::string::npos);
  CHECK(Json::parse(text)["records"][0] == j);
}

TEST_CASE("Each enumeration's names are one table: its values in order, each name read back", "[json]") {
  check_round_trip(kEndReasonNames);
  check_round_trip(kBifurcationKindNames);
  check_round_trip(kFamilyKindNames);
  check_round_trip(kStatusNames);
  check_round_trip(kPhaseNames);
  check_round_trip(kEventKindNames);
  check_round_trip(kRulesNames);
  check_round_trip(kJacobianNames);
  check_round_trip(kGaitNames);
  // The files' flag values are the enumerators' values, in order (the end reasons from 0 up).
  for (std::size_t i = 0; i < kEndReasons.size(); ++i) CHECK(static_cast<std::size_t>(kEndReasons[i]) == i);
  for (std::size_t i = 0; i < kFileStatuses.size(); ++i)
    CHECK(static_cast<int>(kFileStatuses[i]) == int(i) - 1);
  // The C++ names are the files' spelling, which users' scripts read.
  CHECK(end_reason_name(EndReason::stops_bounding_stable_gaits) == "stops_bounding_stable_gaits");
  CHECK(flag_set(kPhaseNames).meanings ==
        "single_before_vlo single_after_vlo double_support flight_before_apex flight_after_apex");
}
