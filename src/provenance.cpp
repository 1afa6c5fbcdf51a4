#include "provenance.hpp"

#include <ctime>

#include "h5.hpp"
#include "slipwalk_revision.hpp"

namespace slipwalk {
namespace {

std::string shell_quoted(const std::string& word) {
  if (!word.empty() && word.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789-_=./,:+@%") == std::string::npos) {
    return word;
  }
  std::string quoted = "'";
  for (char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

} // namespace

Provenance make_provenance(const std::string& program, int argc, char** argv) {
  Provenance p{program, kSlipwalkVersion, kSlipwalkGitRevision, {}, {}};
  for (int i = 0; i < argc; ++i) {
    if (i > 0) p.command_line += ' ';
    p.command_line += shell_quoted(argv[i]);
  }
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  p.created_utc = buffer;
  return p;
}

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

} // namespace slipwalk
