#pragma once
/// \file
/// A scan as scan_grid runs it: over the processes of a team (scan_team.hpp), its chunks
/// streamed to the journal `<output>.partial` (scan_journal.hpp) as they complete, continued
/// from that journal with `resume`, and the file written once every chunk is in. Rank 0 owns the
/// journal and the file, computes chunks itself and hands the other ranks theirs.
///
/// A scan whose results fit in its memory budget (kInMemoryResultBytes unless asked) keeps them
/// in memory and writes the file from there, uncompressed (a few hundred MiB at most); it gives
/// its journal the chunks done once a second, as often as the journal syncs them to disk, and at
/// an interruption: a scan of less than a second writes none, one interrupted (SIGINT, SIGTERM)
/// or failing loses none, one killed (SIGKILL) at most the last second's. The journal is read
/// back only for the chunks an earlier run left in it. A larger scan streams: each chunk goes to
/// the journal as it completes, and the file, compressed, is assembled from the journal chunk by
/// chunk, in memory independent of the grid's size.
#include <cstdint>
#include <optional>
#include <string>

#include <slipwalk/scan.hpp>

#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/provenance.hpp>
#include <slipwalk/io/scan_file.hpp>

namespace slipwalk {

class ScanTeam;

/// The largest results a scan keeps in memory [bytes].
inline constexpr std::int64_t kInMemoryResultBytes = std::int64_t{256} << 20;
/// The largest memory budget scan_grid takes [MiB]: 1 PiB, whose bytes an int64 still counts.
inline constexpr std::int64_t kMaxMemoryMiB = std::int64_t{1} << 30;

/// A scan_grid run as its command line asks for it, validated (but for the paths, which rank 0
/// checks).
struct ScanCampaign {
  ScanSpec spec;
  Integrator integrator;
  int threads = 0;             ///< of each process; 0: all cores
  std::int64_t chunk_size = 0; ///< configurations a chunk (check_chunk_size)
  std::string output = "scan.h5";
  std::string config_path; ///< the experiment file read, which no output may replace; "" for none
  bool overwrite = false;
  bool resume = false;
  bool quiet = false;
  std::int64_t memory_budget = kInMemoryResultBytes; ///< the most results kept in memory [bytes]
};

/// What a finished scan reports, on rank 0.
struct ScanCampaignReport {
  ScanRun run;
  ScanSummary summary;
};

/// Joins the processes of this scan into `team` (one without mpirun): -1 when they go on, else
/// the exit code, with a one-line error printed (by rank 0 where the ranks were given different
/// arguments). The other ranks' standard output and error are then closed: their messages would
/// repeat rank 0's.
int join_scan_team(int* argc, char*** argv, std::optional<ScanTeam>& team);

/// Runs `campaign` as this process's part of `team`; returns the exit code: 0 when the file is
/// written (`report` then filled on rank 0), 130 when interrupted (the journal then holds every
/// chunk completed, and a line on stderr says so), 1 after a one-line error.
int run_scan_campaign(ScanTeam& team, const ScanCampaign& campaign, const Provenance& provenance,
                      ScanCampaignReport& report);

} // namespace slipwalk
