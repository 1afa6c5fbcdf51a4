#pragma once
/// \file
/// step_size_study's command line, parsed and validated apart from its run, for the app and its
/// fuzzer.
#include <slipwalk/walker.hpp>

#include <slipwalk/io/integrators.hpp>

namespace slipwalk {

/// What step_size_study is asked to do, validated.
struct StepSizeStudyCommand {
  WalkSettings settings; ///< its rules, and its goal: the strides to walk
  Integrator reference{"cvode", {1e-12, 1e-14, 0.01}};
};

/// Parses and validates step_size_study's arguments into `command`: -1 when the study should go
/// on, else the exit code, with the help or a one-line error printed.
int parse_step_size_study_command(int argc, const char* const* argv, StepSizeStudyCommand& command);

} // namespace slipwalk
