#include "file_header.hpp"

#include "h5.hpp"

namespace slipwalk {

void write_header(hid_t root, const std::string& kind, std::int64_t schema, const std::string& title,
                  const Provenance& p) {
  h5::write_attribute(root, "slipwalk_file", kind);
  h5::write_attribute(root, "slipwalk_schema", schema);
  h5::write_attribute(root, "Conventions", std::string("CF-1.8"));
  h5::write_attribute(root, "title", title);
  h5::write_attribute(root, "program", p.program);
  h5::write_attribute(root, "version", p.version);
  h5::write_attribute(root, "git_revision", p.git_revision);
  h5::write_attribute(root, "command_line", p.command_line);
  h5::write_attribute(root, "created_utc", p.created_utc);
}

void write_model(hid_t object, const ModelParameters& model) {
  h5::write_attribute(object, "mass", model.mass);
  h5::write_attribute(object, "leg_length", model.leg_length);
  h5::write_attribute(object, "stiffness", model.stiffness);
  h5::write_attribute(object, "gravity", model.gravity);
}

void write_integrator(hid_t object, const Integrator& integrator) {
  h5::write_attribute(object, "integrator", integrator.name);
  if (integrator.name == "cvode") {
    h5::write_attribute(object, "rtol", integrator.cvode.relative_tolerance);
    h5::write_attribute(object, "atol", integrator.cvode.absolute_tolerance);
    h5::write_attribute(object, "max_step", integrator.cvode.max_step);
  }
}

} // namespace slipwalk
