#pragma once
/// \file
/// A file's content in memory, in the data model of netCDF-4 (and so of xarray): dimensions,
/// each with a coordinate variable of its name, variables on them, and attributes. A file
/// writer builds one and writes it (write_dataset); the Python module turns the same one into
/// an xarray.Dataset. A file and a Python result so hold the same fields by construction.
///
/// The fields of a struct that reaches a file are one table of Field entries (name, units,
/// long name, type, and how to read it from a record), next to the struct's file layout
/// (walk_file.hpp, fixed_points_file.hpp): the writers, the Python module and any reader take
/// the layout from there.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <slipwalk/enum_names.hpp>
#include <slipwalk/model.hpp>

#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

struct Integrator; // integrators.hpp

/// An attribute's value: text, a number, or a small integer array (CF `flag_values`).
using AttributeValue = std::variant<std::string, double, std::int64_t, std::vector<std::int8_t>>;

struct Attribute {
  std::string name;
  AttributeValue value;
};

/// A variable's values, row-major over its dimensions: its own, or (a span) the caller's, for
/// large arrays that outlive the Dataset (a scan's results, written or converted in place).
using Values =
    std::variant<std::vector<double>, std::vector<std::int8_t>, std::vector<std::int32_t>,
                 std::span<const double>, std::span<const std::int8_t>, std::span<const std::int32_t>>;

struct Variable {
  std::string name;
  std::vector<std::string> dims;
  Values values;
  std::vector<Attribute> attributes; ///< `long_name`, `units` (where it has one), then any others
};

/// A file's root group, or one of its groups (a netCDF-4 group: xarray opens each on its own,
/// `xr.open_dataset(path, group=name)`).
struct Dataset {
  std::string name;                  ///< a group's name; "" for the root
  std::vector<Attribute> attributes; ///< the group's own
  std::vector<Variable> dimensions;  ///< coordinate variables, each on the dimension of its name
  std::vector<Variable> variables;   ///< in the order they are written
  std::vector<Dataset> groups;       ///< written after the variables, in their order

  /// Adds a dimension with its coordinate values; `units` may be empty.
  void add_dimension(std::string name, Values values, std::string units, std::string long_name);
  /// Adds a variable on `dims` (each added before); `units` may be empty. Returns it, for more
  /// attributes.
  Variable& add_variable(std::string name, std::vector<std::string> dims, Values values,
                         std::string long_name, std::string units = "");
  /// Appends `more` to the group's attributes.
  void add_attributes(const std::vector<Attribute>& more);
  /// Adds an empty group `name` and returns it.
  Dataset& add_group(std::string name);

  /// The length of dimension `name`; throws Error if there is none.
  std::size_t dimension_size(std::string_view name) const;
};

/// The attributes of a root or a group as the files and Python give them: each number that the
/// registry names followed by its units (`stiffness_units = "N m-1"`), as an attribute has no
/// attributes of its own.
std::vector<Attribute> with_units(const std::vector<Attribute>& attributes);

/// first, first + 1, ..., first + count - 1: the values of an index dimension.
std::vector<std::int32_t> index_values(std::size_t count, int first = 0);

/// The storage type of a field's variable.
enum class FieldType : std::int8_t { float64, int8, int32 };

/// CF `flag_values` and `flag_meanings` of an int8 enumeration.
struct FlagSet {
  std::vector<std::int8_t> values;
  std::string meanings; ///< space-separated, in the order of `values`
};

/// The flags of a yes/no field: 0 named `no`, 1 named `yes`.
inline FlagSet yes_no(const std::string& no, const std::string& yes) { return {{0, 1}, no + ' ' + yes}; }

/// The flags of every value of `all`, named by `names` (an EnumNames or a function).
template <class Enum, std::size_t N, class Names>
FlagSet flag_set(const std::array<Enum, N>& all, const Names& names) {
  FlagSet f;
  for (Enum e : all) {
    f.values.push_back(static_cast<std::int8_t>(e));
    if (!f.meanings.empty()) f.meanings += ' ';
    f.meanings += names(e);
  }
  return f;
}

/// The flags of every value `names` names.
template <class Enum, std::size_t N>
FlagSet flag_set(const EnumNames<Enum, N>& names) {
  return flag_set(names.values(), names);
}

/// One field of the struct `Record` as it reaches a file: a variable on the records' dimension
/// and, where `extra` names one, a second dimension (a value per leg, per eigenvalue).
template <class Record>
struct Field {
  const char* name;
  const char* units; ///< UDUNITS ("m s-1"; "1" dimensionless); "" for a count or an index
  const char* long_name;
  FieldType type;
  /// The value in `record` at index `i` of the extra dimension (0 where there is none). Integer
  /// fields return their integer, exactly representable as a double.
  double (*value)(const Record& record, int i);
  /// Sets that value in `record` from `v`, for the file's reader (the inverse of `value`).
  void (*set)(Record& record, int i, double v);
  const char* extra = nullptr;  ///< the second dimension, if any
  FlagSet (*flags)() = nullptr; ///< for an enumeration: its CF flags (values 0 and 1: a yes/no)
  /// Where the value goes in the record's JSON object (json.hpp), as a JSON pointer in which
  /// `#` stands for the index along `extra` ("/eigenvalues/#/re"); nullptr: "/name", or
  /// "/name/#" with an extra dimension; "": not in the JSON.
  const char* json = nullptr;
  int json_digits = 17; ///< significant digits the JSON keeps (17: every bit)
};

/// Adds a variable for each of `fields` on `dimension` (added before, of length
/// records.size()), and its `extra` dimension where it has one.
template <class Record, std::size_t N>
void add_fields(Dataset& d, const std::string& dimension, const std::array<Field<Record>, N>& fields,
                std::span<const Record> records) {
  for (const Field<Record>& f : fields) {
    const int width = f.extra ? static_cast<int>(d.dimension_size(f.extra)) : 1;
    std::vector<double> v;
    v.reserve(records.size() * width);
    for (const Record& r : records) {
      for (int i = 0; i < width; ++i) v.push_back(f.value(r, i));
    }
    const auto as = [&v]<class T>(std::vector<T> out) -> Values {
      out.reserve(v.size());
      for (double x : v) out.push_back(static_cast<T>(x));
      return out;
    };
    Values values = f.type == FieldType::float64 ? Values(std::move(v))
                    : f.type == FieldType::int8  ? as(std::vector<std::int8_t>{})
                                                 : as(std::vector<std::int32_t>{});
    std::vector<std::string> dims{dimension};
    if (f.extra) dims.emplace_back(f.extra);
    Variable& added = d.add_variable(f.name, std::move(dims), std::move(values), f.long_name, f.units);
    if (f.flags) {
      FlagSet flags = f.flags();
      added.attributes.push_back({"flag_values", std::move(flags.values)});
      added.attributes.push_back({"flag_meanings", std::move(flags.meanings)});
    }
  }
}

/// The attributes every slipwalk file's root begins with: its kind (`slipwalk_file`) and layout
/// version (`slipwalk_schema`), which readers check, the CF conventions, a title, and the
/// provenance (program, version, git revision, command line, UTC time).
std::vector<Attribute> header_attributes(const std::string& kind, std::int64_t schema,
                                         const std::string& title, const Provenance& p);

/// The model parameters as attributes: mass, leg_length, stiffness, gravity.
std::vector<Attribute> model_attributes(const ModelParameters& model);

/// The integrator as attributes: `integrator`, and for CVODE `rtol`, `atol` and `max_step`.
std::vector<Attribute> integrator_attributes(const Integrator& integrator);

/// Writes `d` to the HDF5 file `path`, replacing anything there (callers write to a temporary
/// name: see PendingOutput), with dimensions as netCDF-4 dimension scales, variables chunked
/// and deflate-compressed, groups as HDF5 groups.
void write_dataset(const std::string& path, const Dataset& d);

} // namespace slipwalk
