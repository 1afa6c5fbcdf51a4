#include <slipwalk/io/progress.hpp>

#include <unistd.h>

#include <cstdio>

#include <slipwalk/io/output_file.hpp>

namespace slipwalk {

Progress::Progress(std::string label, std::int64_t total, bool enabled)
    : label_(std::move(label)), total_(total), enabled_(enabled), terminal_(isatty(STDERR_FILENO) != 0) {}

bool Progress::operator()(std::int64_t done) {
  if (interrupted()) return false;
  if (!enabled_) return true;
  const Clock::time_point now = Clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since_last = std::chrono::duration<double>(now - last_).count();
  // Quiet for the first second; then a terminal line ten times a second, a log line every 10 s.
  if (elapsed < 1.0 || since_last < (terminal_ ? 0.1 : 10.0)) return true;
  last_ = now;
  const double fraction = total_ > 0 ? double(done) / double(total_) : 1.0;
  const double remaining = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "%s%s: %lld/%lld (%.0f%%), %.1f s elapsed, about %.0f s left%s", terminal_ ? "\r" : "",
               label_.c_str(), static_cast<long long>(done), static_cast<long long>(total_), 100.0 * fraction,
               elapsed, remaining, terminal_ ? "\033[K" : "\n");
  std::fflush(stderr);
  drawn_ = terminal_;
  return true;
}

void Progress::finish() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

} // namespace slipwalk
