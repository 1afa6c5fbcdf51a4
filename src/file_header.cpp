#include "file_header.hpp"

#include <slipwalk/io/dataset.hpp>

namespace slipwalk {

void write_header(hid_t root, const std::string& kind, std::int64_t schema, const std::string& title,
                  const Provenance& p) {
  write_attributes(root, header_attributes(kind, schema, title, p));
}

void write_model(hid_t object, const ModelParameters& model) {
  write_attributes(object, model_attributes(model));
}

void write_integrator(hid_t object, const Integrator& integrator) {
  write_attributes(object, integrator_attributes(integrator));
}

} // namespace slipwalk
