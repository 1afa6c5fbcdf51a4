#include "scan_team.hpp"

#include <cstdlib>
#include <cstring>
#include <vector>

#include <slipwalk/io/error.hpp>

#if SLIPWALK_WITH_MPI
#include <mpi.h>
#endif

namespace slipwalk {
namespace {

[[maybe_unused]] constexpr int kRequestTag = 1; ///< worker -> 0: a chunk, please
[[maybe_unused]] constexpr int kChunkTag = 2;   ///< 0 -> worker: the chunk's index, or -1
[[maybe_unused]] constexpr int kResultTag = 3;  ///< worker -> 0: the chunk's index, then its results

} // namespace

#if SLIPWALK_WITH_MPI

bool ScanTeam::built_with_mpi() { return true; }

ScanTeam::ScanTeam(int* argc, char*** argv) {
  // Started by mpirun, mpiexec or srun (their environment says so), or alone: then as without
  // MPI, rather than as a singleton MPI job, which would start OpenMPI's daemon for nothing.
  const bool launched =
      std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") || std::getenv("PMI_RANK");
  if (!launched) return;
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
    throw Error("MPI could not be initialised");
  }
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  running_workers_ = size_ - 1;
}

ScanTeam::~ScanTeam() {
  if (initialized_) MPI_Finalize();
}

bool ScanTeam::agree(std::uint64_t hash) const {
  if (!initialized_) return true;
  unsigned long long mine = hash;
  unsigned long long low = 0;
  unsigned long long high = 0;
  MPI_Allreduce(&mine, &low, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD);
  MPI_Allreduce(&mine, &high, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD);
  return low == high;
}

bool ScanTeam::broadcast(bool ok) const {
  if (!initialized_) return ok;
  int flag = ok ? 1 : 0;
  MPI_Bcast(&flag, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return flag != 0;
}

void ScanTeam::abort(int code) const {
  if (initialized_) MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

int ScanTeam::serve(const std::function<std::int64_t()>& next,
                    const std::function<void(std::int64_t, const char*, std::size_t)>& received) {
  if (!initialized_) return 0;
  for (;;) {
    int waiting = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
    if (!waiting) return running_workers_;
    if (status.MPI_TAG == kRequestTag) {
      long long dummy = 0;
      MPI_Recv(&dummy, 1, MPI_LONG_LONG, status.MPI_SOURCE, kRequestTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      long long chunk = next();
      MPI_Send(&chunk, 1, MPI_LONG_LONG, status.MPI_SOURCE, kChunkTag, MPI_COMM_WORLD);
      if (chunk < 0) --running_workers_;
    } else {
      int count = 0;
      MPI_Get_count(&status, MPI_BYTE, &count);
      std::vector<char> message(static_cast<std::size_t>(count));
      MPI_Recv(message.data(), count, MPI_BYTE, status.MPI_SOURCE, kResultTag, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      if (message.size() < sizeof(long long)) throw Error("internal: an MPI message without its chunk");
      long long chunk = 0;
      std::memcpy(&chunk, message.data(), sizeof chunk);
      received(chunk, message.data() + sizeof chunk, message.size() - sizeof chunk);
    }
  }
}

std::int64_t ScanTeam::request() const {
  long long none = 0;
  long long chunk = -1;
  MPI_Send(&none, 1, MPI_LONG_LONG, 0, kRequestTag, MPI_COMM_WORLD);
  MPI_Recv(&chunk, 1, MPI_LONG_LONG, 0, kChunkTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return chunk;
}

void ScanTeam::send(std::int64_t chunk, const std::string& bytes) const {
  std::string message(sizeof(long long), '\0');
  const long long index = chunk;
  std::memcpy(message.data(), &index, sizeof index);
  message += bytes;
  if (message.size() > std::size_t(INT32_MAX))
    throw Error("internal: a chunk's results exceed an MPI message");
  MPI_Send(message.data(), static_cast<int>(message.size()), MPI_BYTE, 0, kResultTag, MPI_COMM_WORLD);
}

#else

bool ScanTeam::built_with_mpi() { return false; }
ScanTeam::ScanTeam(int*, char***) {}
ScanTeam::~ScanTeam() = default;
bool ScanTeam::agree(std::uint64_t) const { return true; }
bool ScanTeam::broadcast(bool ok) const { return ok; }
void ScanTeam::abort(int code) const { std::_Exit(code); }
int ScanTeam::serve(const std::function<std::int64_t()>&,
                    const std::function<void(std::int64_t, const char*, std::size_t)>&) {
  return 0;
}
std::int64_t ScanTeam::request() const { return -1; }
void ScanTeam::send(std::int64_t, const std::string&) const {}

#endif

} // namespace slipwalk
