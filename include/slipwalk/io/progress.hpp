#pragma once
/// \file
/// A progress report on stderr for runs longer than a second: one updating line on a terminal,
/// occasional plain lines otherwise (logs, CI). Also the scan's cancellation point: it returns
/// false once SIGINT or SIGTERM has arrived.
#include <chrono>
#include <cstdint>
#include <string>

namespace slipwalk {

class Progress {
 public:
  Progress(std::string label, std::int64_t total, bool enabled);

  /// Reports `done` of the total if it is time to; false if the run was interrupted.
  bool operator()(std::int64_t done);

  /// Ends the updating line, if one was drawn.
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  std::string label_;
  std::int64_t total_;
  bool enabled_;
  bool terminal_;
  bool drawn_ = false;
  Clock::time_point start_ = Clock::now();
  Clock::time_point last_ = start_;
};

} // namespace slipwalk
