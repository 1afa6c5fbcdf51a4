#pragma once
/// \file
/// write_dataset's body, for a writer that goes on after the Dataset (the streamed scan file).
#include <slipwalk/io/dataset.hpp>

#include "h5.hpp"

namespace slipwalk {

/// Writes the attributes, dimensions and variables of `d` into `file`.
void write_into(h5::Writer& file, const Dataset& d);

} // namespace slipwalk
