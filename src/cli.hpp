#pragma once
/// \file
/// Command-line pieces the apps share (CLI11): options that override a settings object only when
/// given, so that the precedence defaults < config file < command line needs no bookkeeping,
/// and the one-line error convention.
#include <CLI/CLI.hpp>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <slipwalk/parameters.hpp>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/integrators.hpp>

namespace slipwalk {

/// Options bound to fields of a Target, applied by apply() only where given on the command line.
template <class Target>
class Overrides {
 public:
  explicit Overrides(Target defaults = {}) : defaults_(std::move(defaults)) {}

  /// `access(target)` returns a reference to the field the option sets; help shows its default.
  template <class T, class Access>
  CLI::Option* add(CLI::App& app, const std::string& flags, const std::string& help, Access access) {
    auto value = std::make_shared<T>();
    CLI::Option* option = app.add_option(flags, *value, help);
    std::ostringstream shown;
    shown << access(defaults_);
    option->default_str(shown.str());
    setters_.push_back([option, value, access](Target& t) {
      if (option->count() > 0) access(t) = *value;
    });
    return option;
  }

  void apply(Target& target) const {
    for (const auto& set : setters_) set(target);
  }

 private:
  Target defaults_;
  std::vector<std::function<void(Target&)>> setters_;
};

/// A parameter's help: its long name and units, "leg stiffness [N m-1]".
inline std::string help_text(Parameter p) {
  const ParameterInfo& r = info(p);
  return std::string(r.long_name) + (r.units.empty() ? "" : " [" + std::string(r.units) + "]");
}

/// --<flag> of each of the model's parameters (the registry's rows of kind model) on the
/// ModelParameters that `model` picks.
template <class Target, class Model>
void add_model_options(CLI::App& app, Overrides<Target>& o, Model model) {
  for (Parameter p : kModelParameters) {
    o.template add<double>(app, "--" + std::string(info(p).flag), help_text(p),
                           [model, p](Target& t) -> double& { return model_field(model(t), p); });
  }
}

/// --integrator, --rtol, --atol and --max-step, setting `integrator` (whose values are the
/// defaults shown); check() after parsing.
class IntegratorOptions {
 public:
  IntegratorOptions(CLI::App& app, Integrator& integrator) : integrator_(integrator) {
    app.add_option("--integrator", integrator.name, "rk4, or cvode for the cross-check (where built)")
        ->capture_default_str();
    cvode_ = {
        app.add_option("--rtol", integrator.cvode.relative_tolerance, "CVODE's relative tolerance")
            ->capture_default_str(),
        app.add_option("--atol", integrator.cvode.absolute_tolerance, "CVODE's absolute tolerance [m, m/s]")
            ->capture_default_str(),
        app.add_option("--max-step", integrator.cvode.max_step,
                       "CVODE's largest step [s], 0 for none (a grazing event shorter than a step goes "
                       "unseen)")
            ->capture_default_str()};
  }

  /// Throws Error if the integrator is not valid here, or a CVODE option comes without it.
  void check() const {
    if (const std::string problem = validate(integrator_); !problem.empty()) throw Error(problem);
    for (const CLI::Option* option : cvode_) {
      if (integrator_.name != "cvode" && option->count() > 0) {
        throw Error(option->get_name() + " applies to --integrator cvode only");
      }
    }
  }

 private:
  Integrator& integrator_;
  std::array<CLI::Option*, 3> cvode_{};
};

/// Conventions every app shares; call before adding options. An option given twice takes its
/// last value, so a script can append an override to a command line.
inline void configure_app(CLI::App& app) {
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

/// An option's help with its accepted range: "<text>, <low> to <high>".
inline std::string range_help(const std::string& text, double low, double high) {
  char range[64];
  std::snprintf(range, sizeof range, ", %g to %g", low, high);
  return text + range;
}

/// Throws Error unless `threads` lies in its row's range (1 to kMaxThreads).
inline void check_threads(int threads) {
  if (std::string problem = check_parameter(Parameter::threads, threads); !problem.empty())
    throw Error(problem);
}

/// Prints "<program>: error: <message>" as one line of at most about 500 characters (a message
/// may quote what the user gave: a megabyte, a newline).
inline void print_error(const std::string& program, const std::string& message) {
  std::fprintf(stderr, "%s: error: %s\n", program.c_str(), excerpt(message).c_str());
}

/// Parses argv; on a parse error prints "<program>: error: <what>" and returns its exit code,
/// on --help prints the help and returns 0; returns -1 when the program should go on. An empty
/// argument is refused first: CLI11 2.1 takes it for the name of an option group (which has
/// none) and loops for ever (found by fuzz_walk_command), and no option of ours takes one.
inline int parse_command_line(CLI::App& app, int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '\0') {
      print_error(app.get_name(), "argument " + std::to_string(i) + " is empty");
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    print_error(app.get_name(), e.what());
    return e.get_exit_code() != 0 ? e.get_exit_code() : 2;
  }
  return -1;
}

/// `code`, or 1 where what the app wrote to standard output did not all arrive (a closed pipe,
/// a full device): then one line on standard error says so. Every app's exit path goes through
/// it, as a result that was lost is no success.
inline int checked_exit(const std::string& program, int code) {
  if (std::fflush(stdout) == 0 && std::ferror(stdout) == 0) return code;
  const int error = errno;
  print_error(program, std::string("cannot write standard output: ") +
                           (error != 0 ? std::strerror(error) : "write error"));
  return code == 0 ? 1 : code;
}

/// Runs an app's work, `body()` returning its exit code, and reports how it failed: an Error
/// in one line (exit 1), an interrupt (exit 130, no output written), memory exhausted (exit 1),
/// standard output lost (exit 1, checked_exit).
template <class Body>
int run_reporting(const std::string& program, Body body) {
  try {
    return checked_exit(program, body());
  } catch (const Interrupted&) {
    std::fprintf(stderr, "%s: interrupted; no output written\n", program.c_str());
    return 130;
  } catch (const Error& e) {
    print_error(program, e.what());
  } catch (const std::bad_alloc&) {
    print_error(program, "out of memory");
  }
  return 1;
}

} // namespace slipwalk
