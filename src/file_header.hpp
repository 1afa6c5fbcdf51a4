#pragma once
/// \file
/// The root attributes the file writers share, on an HDF5 id (so private to the I/O library):
/// the header every slipwalk file begins with, the model parameters and the integrator, as
/// dataset.hpp lists them for in-memory datasets.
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

} // namespace slipwalk
