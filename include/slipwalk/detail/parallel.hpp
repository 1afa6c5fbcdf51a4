#pragma once
/// \file
/// The core's threads, the one place that speaks OpenMP: a loop whose iterations are handed out
/// in chunks on demand, a team of threads with a barrier, and the thread counts. Without OpenMP
/// each runs on the calling thread alone, with the same results (every algorithm writes only its
/// own slots, so results do not depend on which thread ran what).
#include <concepts>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace slipwalk::detail {

/// The threads a parallel region starts with by default.
inline int max_threads() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// Sets max_threads() (> 0) for the regions the calling thread starts from now on.
inline void set_max_threads(int threads) {
#ifdef _OPENMP
  omp_set_num_threads(threads);
#else
  (void)threads;
#endif
}

/// This thread's number in its team (0 for the thread that started it, and outside a team).
inline int thread_number() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

/// Whether the calling thread is in a team of more than one.
inline bool in_parallel() {
#ifdef _OPENMP
  return omp_in_parallel() != 0;
#else
  return false;
#endif
}

/// How parallel_for hands out its iterations.
struct LoopSchedule {
  int chunk = 1;              ///< iterations taken at a time
  int threads = 0;            ///< > 0: the team's size; 0: max_threads()
  bool nested_serial = false; ///< run on the calling thread alone if it is in a team already
};

/// body(i) for each i in [begin, end), the iterations taken by the threads of a team in chunks of
/// `schedule.chunk` as they finish their last: iterations whose cost differs widely keep every
/// thread busy.
template <std::integral Index, class Body>
void parallel_for(Index begin, Index end, LoopSchedule schedule, Body&& body) {
#ifdef _OPENMP
  const int threads = schedule.threads > 0 ? schedule.threads : omp_get_max_threads();
  const bool parallel = !(schedule.nested_serial && omp_in_parallel());
#pragma omp parallel for schedule(dynamic, schedule.chunk) num_threads(threads) if (parallel)
  for (Index i = begin; i < end; ++i) body(i);
#else
  (void)schedule;
  for (Index i = begin; i < end; ++i) body(i);
#endif
}

/// body() on each thread of a team of `threads` (0: max_threads()); they may meet at
/// team_barrier().
template <class Body>
void parallel_team(int threads, Body&& body) {
#ifdef _OPENMP
  if (threads <= 0) threads = omp_get_max_threads();
#pragma omp parallel num_threads(threads)
  body();
#else
  (void)threads;
  body();
#endif
}

/// Waits until every thread of the calling thread's team (parallel_team) has reached it.
inline void team_barrier() {
#ifdef _OPENMP
#pragma omp barrier
#endif
}

} // namespace slipwalk::detail
