#include <slipwalk/io/walk_file.hpp>

namespace slipwalk {

Dataset walk_dataset(const WalkSpec& spec, const WalkResult& r, const Provenance& provenance) {
  Dataset d;
  d.add_attributes(header_attributes("walk", kWalkSchemaVersion,
                                     "slipwalk: one walk of the bipedal spring-mass walker", provenance));
  d.add_attributes({{"rules", std::string(rules_name(spec.rules))}, {"integrator", std::string("rk4")}});
  d.add_attributes(model_attributes(spec.model));
  d.add_attributes({{"energy", spec.energy},
                    {"alpha", spec.touchdown_angle},
                    {"start_y", spec.start.y},
                    {"start_vy", spec.start.vy},
                    {"dt", spec.dt},
                    {"steps", std::int64_t{spec.steps}},
                    {"max_stride_time", spec.max_stride_time},
                    {"every", std::int64_t{spec.sample_every}},
                    {"status", std::string(status_name(r.status))},
                    {"t_end", r.end_time},
                    {"steps_taken", std::int64_t{r.steps}},
                    {"strides", std::int64_t{r.strides}},
                    {"max_energy_error", r.max_energy_error},
                    {"integration_steps", r.integration_steps}});
  d.add_dimension("sample", index_values(r.samples.size()), "", "index of the trajectory sample");
  d.add_dimension("event", index_values(r.events.size()), "", "index of the event");
  d.add_dimension("leg", index_values(2, 1), "", "leg, 1 the stance leg of the start");
  add_fields(d, "sample", kTrajectoryFields, std::span<const TrajectorySample>(r.samples));
  add_fields(d, "event", kEventFields, std::span<const TrajectoryEvent>(r.events));
  return d;
}

void write_walk_file(const std::string& path, const WalkSpec& spec, const WalkResult& result,
                     const Provenance& provenance) {
  write_dataset(path, walk_dataset(spec, result, provenance));
}

} // namespace slipwalk
