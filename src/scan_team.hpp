#pragma once
/// \file
/// The processes of one scan: under `mpirun -n N` (where slipwalk is built with MPI) N
/// processes, otherwise one. Rank 0 owns the output (the journal and the final file), computes
/// chunks itself and hands the others theirs on demand: each worker asks for a chunk, computes
/// it and sends its results back, then asks again, so that the cost of a chunk (configurations
/// differ 1000x) never idles a process. MPI stays behind this header: the core knows none of it.
///
/// Rank 0 polls for requests and results from its OpenMP master thread between configurations
/// (MPI_THREAD_FUNNELED), so it needs no thread of its own.
#include <cstdint>
#include <functional>
#include <string>

namespace slipwalk {

class ScanTeam {
 public:
  /// Joins the team (MPI_Init_thread under MPI); `argc` and `argv` as main's.
  ScanTeam(int* argc, char*** argv);
  ~ScanTeam();
  ScanTeam(const ScanTeam&) = delete;
  ScanTeam& operator=(const ScanTeam&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Whether this build has MPI.
  static bool built_with_mpi();

  /// Whether every process holds the same `hash` (collective; scan_journal.hpp's fnv1a).
  bool agree(std::uint64_t hash) const;
  /// Rank 0's `ok` on every process (collective).
  bool broadcast(bool ok) const;
  /// Ends every process of the team at once with exit code `code`.
  [[noreturn]] void abort(int code) const;

  // Rank 0.
  /// Answers the workers' requests and takes in their results, without waiting: `next()` gives
  /// the chunk to hand out (-1 when there is none left), `received(chunk, bytes, size)` takes a
  /// chunk's results. Returns the number of workers not yet told to stop.
  int serve(const std::function<std::int64_t()>& next,
            const std::function<void(std::int64_t, const char*, std::size_t)>& received);

  // A worker.
  /// The next chunk to compute, or -1 when there is none.
  std::int64_t request() const;
  /// Sends the results of `chunk`.
  void send(std::int64_t chunk, const std::string& bytes) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  int running_workers_ = 0;
  bool initialized_ = false;
};

} // namespace slipwalk
