// walk: one configuration of the walker in detail: its VLOs on stdout, its trajectory to HDF5.
#include <cstdio>
#include <string>

#include <slipwalk/trajectory.hpp>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/walk_file.hpp>
#include "cli.hpp"
#include "walk_command.hpp"

namespace {

using namespace slipwalk;

void print_header(const WalkSpec& spec) {
  std::printf(
      "walk: E = %g J, alpha = %.10g rad, start y = %.10g m, vy = %g m/s; rules %s, RK4 dt %g s, up to %d "
      "steps\n",
      spec.energy, spec.touchdown_angle, spec.start.y, spec.start.vy,
      std::string(rules_name(spec.rules)).c_str(), spec.dt, spec.steps);
  std::printf("%7s %11s %12s %13s %12s %16s %13s  %s\n", "stride", "t [s]", "y [m]", "vy [m/s]", "vx [m/s]",
              "step length [m]", "energy error", "gait");
}

void print_vlos(const WalkResult& r) {
  for (const TrajectoryEvent& e : r.events) {
    if (e.event.kind != EventKind::vlo) continue;
    const State<>& s = e.event.state;
    std::printf("%7d %11.6f %12.9f %+13.9f %12.9f %16.9f %+13.2e  %s\n", e.event.count, e.event.t, s.y, s.vy,
                s.vx, e.event.step_length, e.energy_error, std::string(gait_name(e.gait)).c_str());
  }
  std::printf("end: %s at t = %.6f s after %d steps and %d strides; largest energy error %.2e\n",
              std::string(status_name(r.status)).c_str(), r.end_time, r.steps, r.strides, r.max_energy_error);
}

} // namespace

int main(int argc, char** argv) {
  WalkCommand command;
  if (const int code = parse_walk_command(argc, argv, command); code >= 0) return code;
  return run_reporting("walk", [&] {
    const WalkResult result = run_walk(command.spec, !command.output.empty() || command.json);
    if (command.json) {
      std::fputs(walk_json(result).c_str(), stdout);
    } else {
      print_header(command.spec);
      print_vlos(result);
    }
    if (command.output.empty()) return 0;
    // The table is out whatever becomes of the file.
    std::fflush(stdout);
    // Only now: until here an interrupt may kill the process, as nothing is on disk yet.
    install_interrupt_handler();
    PendingOutput pending(command.output, command.overwrite);
    write_walk_file(pending.temporary(), command.spec, result, make_provenance("walk", argc, argv));
    if (interrupted()) throw Interrupted();
    pending.commit();
    if (!command.json) {
      std::printf("wrote %s: %zu samples, %zu events\n", command.output.c_str(), result.samples.size(),
                  result.events.size());
    }
    return 0;
  });
}
