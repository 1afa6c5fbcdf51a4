#pragma once
/// \file
/// What the file writers and readers share over HDF5 ids (so private to the I/O library):
/// attributes written to an object, and the root attributes dataset.hpp lists read back and
/// checked: the header every slipwalk file begins with, the model parameters, the rule set and
/// the integrator.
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

namespace h5 {
class Reader;
}

/// Throws Error unless `file` is a slipwalk file of `kind` (its `slipwalk_file`) in the layout
/// version `schema` this build reads.
void check_header(const h5::Reader& file, const std::string& kind, std::int64_t schema);

/// The provenance attributes header_attributes wrote.
Provenance read_provenance(const h5::Reader& file);

/// The model parameters at the root, validated (positive, finite).
ModelParameters read_model(const h5::Reader& file);

/// The `rules` attribute: physical or seed.
Rules read_rules(const h5::Reader& file);

/// The integrator at the root, validated as a record (validate_record: a file may name CVODE
/// where this build has none).
Integrator read_integrator(const h5::Reader& file);

} // namespace slipwalk
