#pragma once
/// \file
/// The root attributes the file writers and readers share (HDF5 ids, so private to the I/O
/// library): the header every slipwalk file begins with, the model parameters, the rule set
/// and the integrator, as dataset.hpp lists them for in-memory datasets.
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include <slipwalk/io/dataset.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/provenance.hpp>
#include <slipwalk/model.hpp>

namespace slipwalk {

/// Writes `attributes` to `object` (a file's root or a dataset), in their order.
void write_attributes(hid_t object, const std::vector<Attribute>& attributes);

/// The attributes every slipwalk file's root begins with: its kind (`slipwalk_file`) and layout
/// version (`slipwalk_schema`), which readers check, the CF conventions, a title, and the
/// provenance (program, version, git revision, command line, UTC time).
void write_header(hid_t root, const std::string& kind, std::int64_t schema, const std::string& title,
                  const Provenance& p);

/// The model parameters as attributes of `object`: mass, leg_length, stiffness, gravity.
void write_model(hid_t object, const ModelParameters& model);

/// Writes `integrator` as attributes of `object` (a file's root): `integrator`, and for CVODE
/// `rtol`, `atol` and `max_step`.
void write_integrator(hid_t object, const Integrator& integrator);

namespace h5 {
class Reader;
}

/// Throws Error unless `file` is a slipwalk file of `kind` (its `slipwalk_file`) in the layout
/// version `schema` this build reads.
void check_header(const h5::Reader& file, const std::string& kind, std::int64_t schema);

/// The provenance attributes write_header wrote.
Provenance read_provenance(const h5::Reader& file);

/// The model parameters at the root, validated (positive, finite).
ModelParameters read_model(const h5::Reader& file);

/// The `rules` attribute: physical or seed.
Rules read_rules(const h5::Reader& file);

/// The integrator at the root, validated as a record (validate_record: a file may name CVODE
/// where this build has none).
Integrator read_integrator(const h5::Reader& file);

} // namespace slipwalk
