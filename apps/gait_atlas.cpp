// gait_atlas: families of periodic gaits by continuation, their bifurcations, and the curves in a
// parameter plane that bound the regions of stable walking.
#include <cstdio>
#include <optional>
#include <string>

#include <slipwalk/atlas.hpp>
#include <slipwalk/detail/parallel.hpp>

#include <slipwalk/io/atlas_file.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/progress.hpp>
#include "cli.hpp"
#include "gait_atlas_command.hpp"

using namespace slipwalk;

int main(int argc, char** argv) {
  GaitAtlasCommand c;
  if (const int code = parse_gait_atlas_command(argc, argv, c); code >= 0) return code;
  return run_reporting("gait_atlas", [&] {
    if (c.threads > 0) detail::set_max_threads(c.threads);
    install_interrupt_handler();
    // Each stage's progress line, made when the stage knows its total.
    std::optional<Progress> progress;
    const AtlasReport report = make_atlas_report(c.spec, c.start, [&](const char* label) -> AtlasProgress {
      if (progress) progress->finish();
      progress.reset();
      return [&, label](std::int64_t done, std::int64_t total) {
        if (!progress) progress.emplace(std::string("gait_atlas: ") + label, total, !c.quiet);
        return (*progress)(done);
      };
    });
    if (progress) progress->finish();
    if (interrupted()) {
      std::fprintf(stderr, "gait_atlas: interrupted; no output written\n");
      return 130;
    }
    if (!c.output.empty()) {
      PendingOutput pending(c.output, c.overwrite);
      write_atlas_file(pending.temporary(), report, make_provenance("gait_atlas", argc, argv));
      if (interrupted()) {
        std::fprintf(stderr, "gait_atlas: interrupted; no output written\n");
        return 130;
      }
      pending.commit();
    }
    if (c.json) {
      std::fputs(atlas_json(report).c_str(), stdout);
    } else {
      std::fputs(atlas_summary(report).c_str(), stdout);
      if (!c.output.empty()) std::printf("wrote %s\n", c.output.c_str());
    }
    return 0;
  });
}
