#include "file_header.hpp"

#include <slipwalk/parameters.hpp>

#include <slipwalk/io/config.hpp>
#include <slipwalk/io/dataset.hpp>
#include <slipwalk/io/error.hpp>
#include "h5.hpp"

namespace slipwalk {

void check_header(const h5::Reader& file, const std::string& kind, std::int64_t schema) {
  if (!file.has_attribute("slipwalk_file") || file.string_attribute("slipwalk_file") != kind) {
    throw Error(file.path() + ": not a slipwalk " + kind + " file (no slipwalk_file = \"" + kind +
                "\" attribute)");
  }
  const std::int64_t found = file.int_attribute("slipwalk_schema");
  if (found != schema) {
    throw Error(file.path() + ": " + kind + " schema version " + std::to_string(found) +
                " is not known to this build (it reads " + std::to_string(schema) + ")");
  }
}

Provenance read_provenance(const h5::Reader& file) {
  return {file.string_attribute("program"), file.string_attribute("version"),
          file.string_attribute("git_revision"), file.string_attribute("command_line"),
          file.string_attribute("created_utc")};
}

ModelParameters read_model(const h5::Reader& file) {
  ModelParameters model;
  for (const Parameter p : kModelParameters)
    model_field(model, p) = file.double_attribute(std::string(parameter_name(p)));
  if (const std::string problem = validate(model); !problem.empty())
    throw Error(file.path() + ": " + problem);
  return model;
}

Rules read_rules(const h5::Reader& file) {
  try {
    return parse_rules(file.string_attribute("rules"));
  } catch (const Error& e) {
    throw Error(file.path() + ": " + e.what());
  }
}

Integrator read_integrator(const h5::Reader& file) {
  Integrator integrator;
  integrator.name = file.string_attribute("integrator");
  if (integrator.name == "cvode") {
    integrator.cvode = {file.double_attribute("rtol"), file.double_attribute("atol"),
                        file.double_attribute("max_step")};
  }
  if (const std::string problem = validate_record(integrator); !problem.empty()) {
    throw Error(file.path() + ": " + problem);
  }
  return integrator;
}

} // namespace slipwalk
