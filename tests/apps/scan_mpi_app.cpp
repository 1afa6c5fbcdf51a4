// scan_grid under mpirun: 2 and 3 processes (3 oversubscribing this machine's cores) give the
// data of one process bit for bit, whatever process computed which chunk; processes given
// different arguments are refused in one line with no file touched.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include <slipwalk/io/scan_file.hpp>
#include "../regression/same_results.hpp"
#include "process.hpp"

using namespace slipwalk;
using namespace slipwalk::testing;
namespace fs = std::filesystem;

namespace {

const std::string kScanGrid = SLIPWALK_SCAN_GRID;
// As CI runs: as root (which OpenMPI refuses unless told), in a container without cross-memory
// attach between processes (its shared-memory transport's single copy fails there), and with 3
// processes on 2 cores; --quiet: mpirun adds no banner of its own to a process's one-line error.
const std::string kMpirun =
    std::string(SLIPWALK_MPIEXEC) +
    " --allow-run-as-root --oversubscribe --quiet --mca btl_vader_single_copy_mechanism none";
/// 6400 configurations in 32 chunks, about a second on one thread: each process gets several.
const std::string kGrid = " --energy-count 16 --alpha-count 16 --y0-count 25 --chunk-size 200 -q";

} // namespace

TEST_CASE("mpirun -n 2 and -n 3 write the data of one process", "[app][scan_grid][mpi]") {
  const ScratchDir dir;
  const std::string one = (dir / "one.h5").string();
  REQUIRE(run(kScanGrid + kGrid + " --threads 2 -o " + one).exit_code == 0);
  const ScanFile reference = read_scan_file(one);
  CHECK(reference.run.processes == 1);
  for (int n : {2, 3}) {
    INFO(n << " processes");
    // (Not "n" + std::to_string(n): GCC 12 warns of an overlap in that concatenation, falsely.)
    const std::string out = (dir / (std::to_string(n) + "_processes.h5")).string();
    const Run r =
        run(kMpirun + " -n " + std::to_string(n) + " " + kScanGrid + kGrid + " --threads 1 -o " + out);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("in each of " + std::to_string(n) + " processes") != std::string::npos);
    const ScanFile f = read_scan_file(out);
    CHECK(f.run.processes == n);
    CHECK(f.configuration == reference.configuration);
    check_same_results(f.results, reference.results);
    CHECK(!fs::exists(out + ".partial"));
  }
}

TEST_CASE("MPI processes given different arguments are refused in one line",
          "[app][scan_grid][mpi][bad-input]") {
  const ScratchDir dir;
  const std::string out = (dir / "out.h5").string();
  // MPMD: two programs of one job, their grids a value apart.
  const Run r = run(kMpirun + " -n 1 " + kScanGrid + kGrid + " -o " + out + " : -n 1 " + kScanGrid + kGrid +
                    " --alpha-count 15 -o " + out);
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(lines(r.err) == 1);
  CHECK(r.err.find("scan_grid: error: the MPI processes were given different arguments") !=
        std::string::npos);
  CHECK(fs::is_empty(dir.path()));
}
