#pragma once
/// \file
/// The root attributes the file writers share (HDF5 ids, so private to the I/O library): the
/// header every slipwalk file begins with, the model parameters and the integrator.
#include <hdf5.h>

#include <cstdint>
#include <string>

#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/provenance.hpp>
#include <slipwalk/model.hpp>

namespace slipwalk {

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
