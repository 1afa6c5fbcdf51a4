// slipwalk_benchmark: the speed of the scan, its kernel and the whole seed pipeline, in figures.
// Not a test: it asserts nothing, it measures. Each figure is the median of several runs, and
// the comparisons (lockstep against one walker at a time, against a Boost.Odeint loop, 1 thread
// against all) are ratios within one run of this program, since the machine may be shared.
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

#include <slipwalk/fixed_points.hpp>
#include <slipwalk/scan.hpp>

#include "cli.hpp"

#ifdef SLIPWALK_WITH_ODEINT
#include <boost/numeric/odeint.hpp>
#endif

namespace {

using namespace slipwalk;

struct Timing {
  double wall;
  double cpu;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// Median wall and CPU seconds of `repeats` calls of f.
Timing median_time(int repeats, const std::function<void()>& f) {
  std::vector<double> wall, cpu;
  for (int i = 0; i < repeats; ++i) {
    const std::clock_t c0 = std::clock();
    const auto t0 = std::chrono::steady_clock::now();
    f();
    wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    cpu.push_back(double(std::clock() - c0) / CLOCKS_PER_SEC);
  }
  return {median(wall), median(cpu)};
}

/// Two computations timed in turn, `repeats` times each, so that both see the same state of a
/// shared machine: their median wall seconds and the median of the ratios b / a of each turn.
struct Paired {
  double a;
  double b;
  double ratio;
};

Paired paired_times(int repeats, const std::function<void()>& a, const std::function<void()>& b) {
  std::vector<double> ta, tb, ratio;
  for (int i = 0; i < repeats; ++i) {
    ta.push_back(median_time(1, a).wall);
    tb.push_back(median_time(1, b).wall);
    ratio.push_back(tb.back() / ta.back());
  }
  return {median(ta), median(tb), median(ratio)};
}

std::string first_line_with(const char* path, const std::string& key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0)
      return line.substr(line.find(':') == std::string::npos ? 0 : line.find(':') + 2);
  }
  return "?";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one, five, fifteen;
  in >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

double peak_rss_mib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

std::size_t bytes_of(const ScanResults& r) {
  const auto b = [](const auto& v) { return v.size() * sizeof(v[0]); };
  return b(r.status) + b(r.strides_completed) + b(r.y_vlo) + b(r.vy_vlo) + b(r.t_vlo) + b(r.step_length) +
         b(r.energy_error) + b(r.t_end) + b(r.integration_steps) + b(r.steps_survived) + b(r.survival_status);
}

/// A run of an app: wall time [s], its RK4 steps (from a scan_grid summary) and peak RSS [MiB].
struct ScanRunMeasure {
  double wall = 0.0;
  double steps = 0.0;
  double peak_rss_mib = 0.0;
  double cpu = 0.0; ///< user and system CPU seconds
  bool ok = false;  ///< exit status 0
};

/// Runs `command` through the shell, which execs it, so that the rusage wait4 gives is the
/// app's own (RUSAGE_CHILDREN would give the largest of every child waited for so far).
ScanRunMeasure measure_command(const std::string& command) {
  ScanRunMeasure m;
  int out[2];
  if (::pipe(out) != 0) return m;
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) return m;
  if (pid == 0) {
    ::dup2(out[1], STDOUT_FILENO);
    ::close(out[0]);
    ::close(out[1]);
    const std::string exec = "exec " + command;
    ::execl("/bin/sh", "sh", "-c", exec.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  ::close(out[1]);
  FILE* p = ::fdopen(out[0], "r");
  char line[512];
  while (p != nullptr && std::fgets(line, sizeof line, p) != nullptr) {
    const std::string text = line;
    const std::size_t at = text.find("RK4 steps: ");
    if (at != std::string::npos) m.steps = std::stod(text.substr(at + 11));
  }
  if (p != nullptr) std::fclose(p);
  int status = 0;
  rusage u{};
  if (::wait4(pid, &status, 0, &u) != pid) return m;
  m.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  m.peak_rss_mib = u.ru_maxrss / 1024.0;
  m.cpu =
      double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
  m.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  return m;
}

/// Makes the compiler keep the computation of `v` (which nothing else reads).
template <class T>
void keep(const T& v) {
  asm volatile("" : : "g"(&v) : "memory");
}

/// ns per RK4 step of the step kernel alone (no events, no guards): one walker's, or a pack of
/// lanes', inlined as in the lockstep.
template <class T, bool DoubleSupport>
double kernel_ns(int steps, int repeats) {
  const ModelConstants<> c = model_constants(ModelParameters{});
  const ModelConstants<T> legs{T(c.mass), T(c.rest_length), T(c.stiffness), T(c.stiffness_per_mass),
                               T(c.gravity)};
  const T lead(0.3);
  const T trail(-0.3);
  const auto f = [&](const State<T>& s) SLIPWALK_INLINE_LAMBDA {
    const LegPull<T> a = leg_pull(s, lead, legs, false);
    if constexpr (!DoubleSupport) return State<T>{s.vx, s.vy, a.ax, a.ay - legs.gravity};
    const LegPull<T> b = leg_pull(s, trail, legs, false);
    return State<T>{s.vx, s.vy, a.ax + b.ax, a.ay + b.ay - legs.gravity};
  };
  const State<T> s{T(0.0), T(0.95), T(1.0), T(0.0)};
  const Timing t = median_time(repeats, [&] {
    State<T> x = s;
    State<T> k = f(x);
    for (int i = 0; i < steps; ++i) {
      x = rk4_step(f, x, k, 1e-4);
      k = f(x);
    }
    keep(x);
  });
  int lanes = 1;
  if constexpr (!std::is_same_v<T, double>) lanes = int(T::size());
  return t.wall * 1e9 / (double(steps) * lanes);
}

#ifdef SLIPWALK_WITH_ODEINT
/// The walker as a straightforward Boost.Odeint program integrates it: runge_kutta4's do_step,
/// each event taken at the end of the first step past its guard (as the seed did), under the
/// phase machine of every other integrator (its guards, resets and failures). A speed baseline.
class OdeintWalker : public PhaseMachine<OdeintWalker> {
 public:
  using Vec = std::array<double, 4>;
  using PhaseMachine::PhaseMachine;

  template <class Observer>
  void step(Observer& observer) {
    start(observer);
    if (status_ != Status::running) return;
    Vec x{flow_.s.x, flow_.s.y, flow_.s.vx, flow_.s.vy};
    const auto rhs = [this](const Vec& v, Vec& d, double) {
      const State<> f = evaluate({v[0], v[1], v[2], v[3]}).derivative;
      d = {f.x, f.y, f.vx, f.vy};
    };
    stepper_.do_step(rhs, x, flow_.t, settings_.dt);
    ++steps_taken_;
    const State<> end{x[0], x[1], x[2], x[3]};
    const Evaluation<> e = evaluate(end);
    const StepCheck<bool> check =
        check_step_end(flow_, mode_, end, e, settings_.rules, settings_.dt, settings_.max_stride_time);
    accept_step(flow_, mode_, end, e, true, check.armed, settings_.dt);
    for (const GuardRule& r : kGuardRules) {
      if (check.fired[static_cast<std::size_t>(r.guard)]) return apply(r.guard, observer);
    }
    if (check.timeout) finish(Status::timeout, observer);
  }

  std::int64_t integration_steps() const { return steps_taken_; }

 private:
  boost::numeric::odeint::runge_kutta4<Vec> stepper_;
  std::int64_t steps_taken_ = 0;
};

struct OdeintWalkers {
  OdeintWalker operator()(const WalkSettings& settings, double energy, VloState start) const {
    return OdeintWalker(settings, energy, start);
  }
};
#endif

} // namespace

int main(int argc, char** argv) {
  CLI::App app{"Benchmark of the scan, its kernel and the seed pipeline; prints medians.",
               "slipwalk_benchmark"};
  configure_app(app);
  int repeats = 5;
  bool million = false;
  app.add_option("--repeats", repeats, "runs of each measurement (the median is printed)")
      ->capture_default_str();
  app.add_flag("--million", million, "also a 100 x 100 x 100 grid: memory and time at scale");
  std::string ten_million;
  app.add_option("--ten-million", ten_million,
                 "also scan_grid on 10^7 configurations over (energy, alpha, y0, stiffness), streamed to a "
                 "file in this folder: its peak RSS and time (minutes)");
  std::string hundred_million;
  app.add_option("--hundred-million", hundred_million,
                 "also find_fixed_points on a scan of 10^8 configurations (mostly invalid_energy) that "
                 "scan_grid writes to a file in this folder: the peak RSS and time of each (minutes)");
  if (const int code = parse_command_line(app, argc, argv); code >= 0) return code;
  if (repeats < 1) {
    std::fprintf(stderr, "slipwalk_benchmark: error: --repeats must be at least 1\n");
    return 1;
  }
  const int cores = detail::max_threads();
  std::printf("slipwalk_benchmark: %s, %d threads, load average at start %s\n",
              first_line_with("/proc/cpuinfo", "model name").c_str(), cores, load_average().c_str());

  const ScanSpec spec; // the seed's scan
  ScanResults r(spec);
  run_scan(spec, 0, spec.grid.size(), r);
  const ScanSummary summary = summarize(spec, r);
  const double steps = double(summary.integration_steps);
  std::printf(
      "\nseed scan: %lld configurations, %lld completed 2 strides, %.0f RK4 steps (stride runs and "
      "survival tests), %d repeats, medians\n",
      static_cast<long long>(spec.grid.size()), static_cast<long long>(summary.completed), steps, repeats);
  std::printf("  %-34s %9s %9s %12s %14s\n", "", "wall [s]", "CPU [s]", "ns/RK4 step", "configs/s");
  const auto line = [&](const char* what, Timing t, int threads) {
    std::printf("  %-34s %9.3f %9.3f %12.1f %14.0f\n", what, t.wall, t.cpu, t.wall * threads * 1e9 / steps,
                spec.grid.size() / t.wall);
  };
  const Timing one_at_a_time = median_time(repeats, [&] {
    ScanResults x(spec);
    for (std::int64_t n = 0; n < spec.grid.size(); ++n) run_configuration(spec, n, x);
  });
  line("one walker at a time, 1 thread", one_at_a_time, 1);
  // The lockstep at 1, 4 and 8 lanes, and at run_scan's kLanes if it is none of them, with the
  // share of lane-steps that advanced a walker.
  Timing lockstep_1{};
  const auto lanes = [&]<int L>(std::integral_constant<int, L>) {
    LaneUse use;
    const Timing t = median_time(repeats, [&] {
      ScanResults x(spec);
      use = {};
      detail::run_scan_lockstep<L>(spec, 0, spec.grid.size(), x, {}, 1, &use);
    });
    const std::string what = "lockstep, " + std::to_string(L) + (L == 1 ? " lane" : " lanes") + ", 1 thread";
    line(what.c_str(), t, 1);
    std::printf("  %-34s %.1f %% of %lld lane-steps advanced a walker\n", "",
                100.0 * use.lane_steps / (double(L) * use.pack_steps),
                static_cast<long long>(L * use.pack_steps));
    if (L == kLanes) lockstep_1 = t;
  };
  lanes(std::integral_constant<int, 1>{});
#if SLIPWALK_SIMD
  lanes(std::integral_constant<int, 4>{});
  lanes(std::integral_constant<int, 8>{});
  if constexpr (kLanes != 1 && kLanes != 4 && kLanes != 8) lanes(std::integral_constant<int, kLanes>{});
#endif
  const Timing lockstep_all = median_time(repeats, [&] {
    ScanResults x(spec);
    run_scan(spec, 0, spec.grid.size(), x, {cores, {}});
  });
  const std::string all = "lockstep (run_scan), " + std::to_string(cores) + " threads";
  line(all.c_str(), lockstep_all, cores);
  std::printf(
      "  lockstep / one at a time, 1 thread: %.2fx faster; parallel efficiency on %d threads: %.0f %%\n",
      one_at_a_time.wall / lockstep_1.wall, cores, 100.0 * lockstep_1.wall / (cores * lockstep_all.wall));
  {
    // The whole scan_grid process on one thread (start-up, the journal, the file written) against
    // the scan alone on one thread, in turn: CPU seconds, which other load on the machine does
    // not inflate as it does wall time.
    char folder[] = "/tmp/slipwalk_benchmark_XXXXXX";
    if (mkdtemp(folder) == nullptr) {
      std::printf("  whole scan_grid process: no temporary folder\n");
    } else {
      const std::string out = std::string(folder) + "/scan.h5";
      const std::string command =
          std::string(SLIPWALK_SCAN_GRID) + " --threads 1 -q --overwrite -o " + out + " > /dev/null";
      std::vector<double> alone, whole, ratio;
      bool ok = true;
      for (int i = 0; i < repeats; ++i) {
        alone.push_back(median_time(1, [&] {
                          ScanResults x(spec);
                          run_scan(spec, 0, spec.grid.size(), x, {1, {}});
                        }).cpu);
        const ScanRunMeasure m = measure_command(command);
        ok = ok && m.ok;
        whole.push_back(m.cpu);
        ratio.push_back(whole.back() / alone.back());
      }
      std::filesystem::remove_all(folder);
      if (!ok) {
        std::printf("  whole scan_grid process: it failed (%s)\n", SLIPWALK_SCAN_GRID);
      } else {
        std::printf(
            "  whole scan_grid process, 1 thread (start-up, journal, file written): %.3f s CPU; the scan "
            "alone %.3f s CPU: %.3fx\n",
            median(whole), median(alone), median(ratio));
      }
    }
  }
#ifdef SLIPWALK_WITH_ODEINT
  {
    ScanSpec strides_only;
    strides_only.survival_steps = 0;
    ScanSpec unlocated = strides_only; // the Odeint program takes events at step ends
    unlocated.locate_events = false;
    ScanResults o(unlocated);
    const Timing odeint = median_time(repeats, [&] {
      o = ScanResults(unlocated);
      run_scan(unlocated, 0, unlocated.grid.size(), o, {1, {}}, OdeintWalkers{});
    });
    const std::int64_t odeint_steps = summarize(unlocated, o).integration_steps;
    ScanResults y(strides_only);
    const Timing ours = median_time(repeats, [&] {
      y = ScanResults(strides_only);
      run_scan(strides_only, 0, strides_only.grid.size(), y, {1, {}});
    });
    const double our_steps = double(summarize(strides_only, y).integration_steps);
    const double odeint_ns = odeint.wall * 1e9 / double(odeint_steps);
    const double our_ns = ours.wall * 1e9 / our_steps;
    std::printf(
        "\n2-stride scan, 1 thread: Boost.Odeint's runge_kutta4, one walker at a time, events at step ends, "
        "%.3f s, %lld steps, %.1f ns/step; slipwalk %.3f s, %.0f steps, %.1f ns/step: %.2fx less time per "
        "step\n",
        odeint.wall, static_cast<long long>(odeint_steps), odeint_ns, ours.wall, our_steps, our_ns,
        odeint_ns / our_ns);
  }
#endif

  constexpr int kKernelSteps = 2000000;
  std::printf("\nRK4 step kernel (no events, no guards), ns per step and trajectory, 1 thread:\n");
  double kernel_at_lanes = 0.0;
  const auto kernel = [&]<int L>(std::integral_constant<int, L>) {
    using Pack = typename detail::Lanes<L>::Pack;
    const double single = kernel_ns<Pack, false>(kKernelSteps / L, repeats);
    const double both = kernel_ns<Pack, true>(kKernelSteps / L, repeats);
    std::printf("  %-22s %10.1f single support %10.1f double support\n",
                (std::to_string(L) + (L == 1 ? " lane" : " lanes")).c_str(), single, both);
    if (L == kLanes) kernel_at_lanes = both;
  };
  kernel(std::integral_constant<int, 1>{});
#if SLIPWALK_SIMD
  kernel(std::integral_constant<int, 4>{});
  kernel(std::integral_constant<int, 8>{});
#endif
  std::printf("  the seed scan at %d lanes (1 thread) costs %.2fx the double-support kernel at %d lanes\n",
              kLanes, lockstep_1.wall * 1e9 / steps / kernel_at_lanes, kLanes);

  {
    // The stride map at the seed scan's fixed points (map dt 1e-4 s), one map at a time (stride
    // and stride_derivatives, each a lockstep of one lane): P alone, P with dP/dz by the
    // variational equations, with one parameter column more, and by Richardson-extrapolated
    // differences (the 8 strides of its stencils in lockstep batches).
    const ScanFixedPoints fp = fixed_points_from_scan(spec, r, 1e-4);
    const auto each_gait = [&](const auto& f) {
      return median_time(repeats, [&] {
        for (const FixedPoint& g : fp.gaits) {
          WalkSettings map;
          map.touchdown_angle = g.alpha;
          map.dt = 1e-4;
          keep(f(map, g));
        }
      });
    };
    const Timing plain =
        each_gait([](const WalkSettings& m, const FixedPoint& g) { return stride(m, g.energy, g.z); });
    const Timing exact = each_gait(
        [](const WalkSettings& m, const FixedPoint& g) { return stride_derivatives(m, g.energy, g.z); });
    ParameterSet alpha;
    alpha.set(index_of(Parameter::alpha));
    const Timing with_alpha = each_gait([&](const WalkSettings& m, const FixedPoint& g) {
      return stride_derivatives(m, g.energy, g.z, alpha);
    });
    const Timing differences = each_gait([](const WalkSettings& m, const FixedPoint& g) {
      return stride_derivatives(m, g.energy, g.z, {}, {JacobianMethod::differences, 1e-6});
    });
    const double n = double(fp.gaits.size());
    std::printf(
        "\nstride map at the %zu fixed points of the seed scan, 1 thread, us per map: P alone %.1f; with "
        "dP/dz "
        "(variational) %.1f, %.2fx; with dP/dz and dP/dalpha %.1f, %.2fx; dP/dz by differences %.1f, %.2fx\n",
        fp.gaits.size(), plain.wall * 1e6 / n, exact.wall * 1e6 / n, exact.wall / plain.wall,
        with_alpha.wall * 1e6 / n, with_alpha.wall / plain.wall, differences.wall * 1e6 / n,
        differences.wall / plain.wall);

    // The same maps in one lockstep batch of kLanes lanes: P alone, and P with dP/dz (the
    // tangent stepping in the lanes with the state), as point mode and the scan's Newton runs
    // compute them; timed in turn.
    const auto in_lanes = [&]<class Job>(std::type_identity<Job>, const auto& emplace) {
      return [&, emplace] {
        std::size_t next = 0;
        Lockstep<kLanes, Job>::run(
            [&](std::optional<Job>& job) {
              if (next == fp.gaits.size()) return false;
              emplace(job, fp.gaits[next++]);
              return true;
            },
            [](Job& job) { keep(job.walker.status()); });
      };
    };
    const auto map_of = [](const FixedPoint& g) {
      WalkSettings map;
      map.touchdown_angle = g.alpha;
      map.dt = 1e-4;
      map.goal = {1, 0};
      return map;
    };
    std::vector<Stride> sink(fp.gaits.size());
    const std::array<Parameter, 0> none{};
    const Paired lanes = paired_times(
        repeats,
        in_lanes(std::type_identity<detail::MapJob>{},
                 [&](auto& job, const FixedPoint& g) {
                   job.emplace(detail::MapJob{Walker(map_of(g), g.energy, g.z), detail::NextVlo{&sink[0]}});
                 }),
        in_lanes(std::type_identity<detail::VariationalJob<0>>{},
                 [&](auto& job, const FixedPoint& g) { job.emplace(map_of(g), g.energy, g.z, none); }));
    std::printf(
        "  in %d lockstep lanes, timed in turn, us per map: P alone %.2f; with dP/dz (variational) %.2f, "
        "%.2fx\n",
        kLanes, lanes.a * 1e6 / n, lanes.b * 1e6 / n, lanes.ratio);
  }

  {
    // Newton from point mode's grid of starts at (839 J, 1.15 rad), 1 thread: each start's
    // strides one at a time (refine_fixed_point, as point mode ran them before), and the strides
    // of many runs in lockstep lanes (as it runs them now).
    WalkSettings map;
    map.touchdown_angle = 1.15;
    map.dt = 1e-4;
    const std::vector<VloState> starts = grid_starts(map, PointSearch{});
    const std::vector<double> energies(starts.size(), 839.0);
    const int threads = detail::max_threads();
    detail::set_max_threads(1);
    const Paired newton = paired_times(
        repeats,
        [&] {
          for (const VloState& z : starts) keep(refine_fixed_point(map, 839.0, z));
        },
        [&] {
          keep(detail::refine_all(starts, energies, [&](std::int64_t) { return map; }, NewtonOptions{},
                                  Rk4Walkers{}, {}));
        });
    detail::set_max_threads(threads);
    std::printf(
        "\nNewton from point mode's %zu starts at E = 839 J, alpha = 1.15 rad, 1 thread, timed in turn: one "
        "stride "
        "at a time %.3f s, their strides in %d lanes %.3f s: %.1fx faster\n",
        starts.size(), newton.a, kLanes, newton.b, 1.0 / newton.ratio);
  }

  {
    // find_fixed_points' point mode at one (E, alpha): 200 symmetric samples, then Newton from
    // 132 starts and the symmetric roots, on all threads.
    WalkSettings map;
    map.touchdown_angle = 1.15;
    map.dt = 1e-4;
    std::size_t found = 0;
    const Timing point = median_time(repeats, [&] { found = fixed_points_at(map, 839.0, {}).size(); });
    std::printf(
        "\npoint mode at E = 839 J, alpha = 1.15 rad, map dt 1e-4 s, %d threads: %.3f s wall, %.3f s CPU, "
        "%zu fixed points\n",
        cores, point.wall, point.cpu, found);
  }

  const Timing pipeline = median_time(repeats, [&] {
    ScanResults x(spec);
    run_scan(spec, 0, spec.grid.size(), x, {cores, {}});
    const ScanFixedPoints fp = fixed_points_from_scan(spec, x, 1e-4);
    if (fp.gaits.empty()) std::printf("no fixed points?\n");
  });
  const Timing fixed_points = median_time(repeats, [&] { fixed_points_from_scan(spec, r, 1e-4); });
  std::printf(
      "\nseed pipeline on %d threads (scan, survival test, fixed points at map dt 1e-4 s): %.3f s wall, "
      "%.3f s CPU; of which fixed points %.3f s\n",
      cores, pipeline.wall, pipeline.cpu, fixed_points.wall);
  std::printf("results: %.0f bytes per configuration (%.1f MiB for the seed scan); peak RSS %.1f MiB\n",
              double(bytes_of(r)) / double(r.size), bytes_of(r) / 1048576.0, peak_rss_mib());

  if (million) {
    ScanSpec big;
    big.grid.energy.count = 100;
    big.grid.alpha.count = 100;
    big.grid.y0_fraction.count = 100;
    ScanResults x(big);
    const auto t0 = std::chrono::steady_clock::now();
    run_scan(big, 0, big.grid.size(), x, {cores, {}});
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const ScanSummary s = summarize(big, x);
    std::printf(
        "\n100 x 100 x 100 grid on %d threads: %.2f s wall, %lld RK4 steps, %.1f ns/RK4 step per thread "
        "(seed scan: %.1f); %.0f bytes per configuration (%.1f MiB); peak RSS %.1f MiB\n",
        cores, wall, static_cast<long long>(s.integration_steps), wall * cores * 1e9 / s.integration_steps,
        lockstep_all.wall * cores * 1e9 / steps, double(bytes_of(x)) / double(x.size),
        bytes_of(x) / 1048576.0, peak_rss_mib());
  }
  if (!ten_million.empty()) {
    // The app itself, as a user runs it (journal, streamed file), in a process of its own so
    // that its peak RSS is its own: 40 x 50 x 100 x 50 configurations.
    const std::string out = ten_million + "/benchmark_1e7.h5";
    const std::string command = std::string(SLIPWALK_SCAN_GRID) +
                                " -q --overwrite --energy-count 40 --alpha-count 50 --y0-count 100 "
                                "--stiffness-min 10000 --stiffness-max 30000 --stiffness-count 50 -o " +
                                out;
    const ScanRunMeasure m = measure_command(command);
    std::remove(out.c_str());
    if (!m.ok || m.steps <= 0) {
      std::printf("\n10^7 configurations: scan_grid failed (%s)\n", command.c_str());
    } else {
      const double ns = m.wall * cores * 1e9 / m.steps;
      const double seed_ns = lockstep_all.wall * cores * 1e9 / steps;
      std::printf(
          "\n10^7 configurations (scan_grid, streamed, %d threads): %.1f s wall, %.0f RK4 steps, %.1f ns/RK4 "
          "step "
          "per thread (seed scan in memory: %.1f, %+.1f %%); peak RSS %.1f MiB\n",
          cores, m.wall, m.steps, ns, seed_ns, 100.0 * (ns / seed_ns - 1.0), m.peak_rss_mib);
    }
  }
  if (!hundred_million.empty()) {
    // The readers in bounded memory: find_fixed_points on a scan of 10^8 configurations, read
    // a chunk at a time. Nearly all of them (energies below 700 J, under the potential energy
    // of every start) end at once as invalid_energy, so the scan takes minutes, not days.
    const std::string out = hundred_million + "/benchmark_1e8.h5";
    const ScanRunMeasure scan = measure_command(std::string(SLIPWALK_SCAN_GRID) +
                                                " -q --overwrite --energy-min 0 --energy-max 700 "
                                                "--energy-count 1000 --alpha-count 100 --y0-count 1000 "
                                                "-o " +
                                                out);
    const ScanRunMeasure find =
        scan.ok ? measure_command(std::string(SLIPWALK_FIND_FIXED_POINTS) + " " + out + " > /dev/null")
                : ScanRunMeasure{};
    std::remove(out.c_str());
    if (!scan.ok || !find.ok) {
      std::printf("\n10^8 configurations: %s failed\n", scan.ok ? "find_fixed_points" : "scan_grid");
    } else {
      std::printf(
          "\n10^8 configurations (energies 0 to 700 J, nearly all invalid_energy): scan_grid %.1f s wall, "
          "peak RSS %.1f MiB; find_fixed_points on its file %.1f s wall, peak RSS %.1f MiB\n",
          scan.wall, scan.peak_rss_mib, find.wall, find.peak_rss_mib);
    }
  }
  std::printf("\nload average at end %s\n", load_average().c_str());
  return 0;
}
