#include "scan_campaign.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include <unistd.h>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/output_file.hpp>
#include <slipwalk/io/progress.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "cli.hpp"
#include "scan_team.hpp"

namespace slipwalk {
namespace {

/// The results of chunk c of a scan, for its journal, a message or the file.
ScanResults chunk_results(const ScanSpec& spec, const Chunking& chunks, std::int64_t c) {
  return ScanResults(spec, chunks.begin(c), chunks.end(c) - chunks.begin(c));
}

/// Copies the configurations that `from` and `to` both hold (a chunk's and the whole grid's).
void copy_configurations(const ScanResults& from, ScanResults& to) {
  const std::int64_t first = std::max(from.first, to.first);
  const std::int64_t count = std::min(from.first + from.size, to.first + to.size) - first;
  if (count <= 0) return;
  for (const ResultField& f : kResultFields) {
    const std::size_t bytes = f.element_size() * static_cast<std::size_t>(f.width(from.strides));
    const auto* source = static_cast<const char*>(f.data(const_cast<ScanResults&>(from)));
    auto* target = static_cast<char*>(f.data(to));
    std::memcpy(target + static_cast<std::size_t>(first - to.first) * bytes,
                source + static_cast<std::size_t>(first - from.first) * bytes,
                static_cast<std::size_t>(count) * bytes);
  }
}

/// Throws Error unless the results `r` of chunk c, read back from the journal, hold at their
/// first configuration what that configuration computes now, bit for bit. A record's checks
/// (checksum, bounds, each configuration's start) cannot tell apart chunks whose starts agree,
/// such as two that differ only in energy or in a model parameter; a result recomputed can, and
/// costs one configuration of a chunk's hundreds or thousands.
void check_recomputed(const ScanRun& run, const Chunking& chunks, std::int64_t c, ScanResults& r) {
  const std::int64_t first = chunks.begin(c);
  ScanResults again(run.spec, first, 1);
  run_scan(run.integrator, run.spec, first, first + 1, again, {1, {}});
  for (const ResultField& f : kResultFields) {
    const std::size_t bytes = f.element_size() * static_cast<std::size_t>(f.width(r.strides));
    if (std::memcmp(f.data(again), f.data(r), bytes) != 0) {
      throw Error("the partial scan's chunk " + std::to_string(c) + " does not hold its configurations' " +
                  std::string(f.name) + ": it is damaged or from another scan; start over with --overwrite");
    }
  }
}

/// The whole scan on rank 0 (which also hands the other ranks their chunks): returns the exit
/// code. The journal holds every chunk completed, by whichever process; `all`, where the results
/// fit in memory, holds them too.
int lead_scan(ScanTeam& team, ScanRun& run, ScanJournal& journal, const ScanCampaign& campaign,
              const Provenance& provenance, ScanSummary& summary) {
  const ScanSpec& spec = run.spec;
  const Chunking chunks = journal.chunking();
  std::optional<ScanResults> all;
  if (spec.grid.size() * static_cast<std::int64_t>(record_bytes(spec.strides)) <= campaign.memory_budget) {
    all.emplace(spec);
    for (std::int64_t c = 0; c < chunks.count(); ++c) {
      if (!journal.done(c)) continue;
      ScanResults r = chunk_results(spec, chunks, c);
      journal.read(c, r);
      check_recomputed(run, chunks, c, r);
      copy_configurations(r, *all);
    }
  }
  // Where the results fit in memory they are held there, and the journal gets them once a second
  // (as often as it syncs them to disk) and at an interruption: a scan of less than a second
  // writes none, one interrupted loses none, one killed at most the last second's.
  std::vector<std::int64_t> held; // chunks in `all` and not yet in the journal
  std::int64_t held_configurations = 0;
  auto journaled_at = std::chrono::steady_clock::now();
  const auto journal_held = [&] {
    for (const std::int64_t c : held) {
      ScanResults r = chunk_results(spec, chunks, c);
      copy_configurations(*all, r);
      journal.append(c, r);
    }
    held.clear();
    held_configurations = 0;
    journaled_at = std::chrono::steady_clock::now();
  };
  // Chunk c is done, its results in `r` (a chunk's, or `all` itself).
  const auto keep = [&](std::int64_t c, const ScanResults& r) {
    if (!all) {
      journal.append(c, r);
      return;
    }
    if (&r != &*all) copy_configurations(r, *all);
    held.push_back(c);
    held_configurations += chunks.end(c) - chunks.begin(c);
    if (std::chrono::steady_clock::now() - journaled_at >= std::chrono::seconds(1)) journal_held();
  };
  const auto is_done = [&](std::int64_t c) {
    return journal.done(c) || std::find(held.begin(), held.end(), c) != held.end();
  };
  Progress progress("scan_grid", chunks.size, !campaign.quiet);
  std::int64_t cursor = 0;
  const auto next = [&]() -> std::int64_t {
    while (cursor < chunks.count() && journal.done(cursor)) ++cursor;
    return cursor < chunks.count() ? cursor++ : -1;
  };
  std::int64_t outstanding = 0; // handed to workers, not yet back
  const auto hand_out = [&]() -> std::int64_t {
    const std::int64_t c = next();
    if (c >= 0) ++outstanding;
    return c;
  };
  const auto received = [&](std::int64_t c, const char* bytes, std::size_t size) {
    if (c < 0 || c >= chunks.count() || is_done(c)) throw Error("internal: a worker sent an unknown chunk");
    ScanResults r = chunk_results(spec, chunks, c);
    if (!set_from_result_bytes(r, bytes, size)) throw Error("internal: a worker's results are damaged");
    keep(c, r);
    --outstanding;
  };
  const auto start = std::chrono::steady_clock::now();
  bool complete = true;
  std::int64_t done_here = 0; // of the chunk this process computes
  // Called inside run_scan's parallel region, which no exception may leave: a failure (of the
  // journal's write, say) cancels the chunk and is thrown after it.
  std::optional<Error> failure;
  const auto poll = [&](std::int64_t done) {
    done_here = done;
    try {
      team.serve(hand_out, received);
    } catch (const Error& e) {
      failure = e;
      return false;
    }
    return progress(journal.configurations_done() + held_configurations + done_here);
  };
  for (std::int64_t c = next(); c >= 0 && complete; c = next()) {
    // Into the whole grid's results where they are in memory, else into the chunk's own.
    std::optional<ScanResults> own;
    ScanResults& r = all ? *all : own.emplace(chunk_results(spec, chunks, c));
    complete = run_scan(run.integrator, spec, chunks.begin(c), chunks.end(c), r, {run.threads, poll});
    done_here = 0;
    if (failure) throw *failure;
    if (complete) keep(c, r);
  }
  // The workers' last chunks.
  while (complete && (team.serve(hand_out, received) > 0 || outstanding > 0)) {
    complete = progress(journal.configurations_done() + held_configurations);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  progress.finish();
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!complete || interrupted()) journal_held();
  journal.sync();
  const std::string partial = campaign.output + ".partial";
  if (!complete || interrupted()) {
    std::fprintf(stderr, "scan_grid: interrupted; %lld of %lld chunks are in %s: continue with --resume\n",
                 static_cast<long long>(journal.chunks_done()), static_cast<long long>(chunks.count()),
                 partial.c_str());
    if (team.size() > 1) team.abort(130);
    return 130;
  }
  // Every chunk is in: the file, from memory or assembled from the journal in index order.
  summary = summarize(spec, ScanResults(spec, 0, 0));
  try {
    PendingOutput pending(campaign.output, campaign.overwrite);
    {
      // A file of results that fit in memory is small enough to leave uncompressed.
      ScanFileWriter file(pending.temporary(), run, provenance, !all.has_value());
      if (all) {
        file.write(*all);
        add_to_summary(summary, *all);
      } else {
        for (std::int64_t c = 0; c < chunks.count(); ++c) {
          if (interrupted()) throw Interrupted();
          ScanResults r = chunk_results(spec, chunks, c);
          journal.read(c, r);
          check_recomputed(run, chunks, c, r);
          file.write(r);
          add_to_summary(summary, r);
        }
      }
      file.close();
    }
    if (interrupted()) throw Interrupted();
    pending.commit();
  } catch (...) {
    // Interrupted, or the disk full: the journal gets what memory holds, and --resume writes the
    // file from it.
    journal_held();
    journal.sync();
    throw;
  }
  std::remove(partial.c_str());
  return 0;
}

/// A worker's part: chunks from rank 0 until there are none. Returns the exit code.
int work(const ScanTeam& team, const ScanRun& run, const Chunking& chunks) {
  for (std::int64_t c = team.request(); c >= 0; c = team.request()) {
    ScanResults r = chunk_results(run.spec, chunks, c);
    if (!run_scan(run.integrator, run.spec, chunks.begin(c), chunks.end(c), r,
                  {run.threads, [](std::int64_t) { return !interrupted(); }})) {
      // Rank 0 was interrupted too (mpirun signals every process) and ends the job; should it
      // not, this process does, after a while.
      std::this_thread::sleep_for(std::chrono::seconds(30));
      team.abort(130);
    }
    std::string bytes;
    append_result_bytes(r, bytes);
    team.send(c, bytes);
  }
  return 0;
}

/// Rank 0's journal for `campaign`: continued, or created; throws Error where neither may be.
ScanJournal open_journal(const ScanCampaign& campaign, const std::string& identity) {
  check_output_path(campaign.output, campaign.overwrite, {campaign.config_path});
  const std::string partial = campaign.output + ".partial";
  check_output_path(partial, true, {campaign.config_path});
  const bool exists = ::access(partial.c_str(), F_OK) == 0;
  if (exists && campaign.resume)
    return ScanJournal::open(partial, identity, campaign.spec, campaign.chunk_size);
  if (exists && !campaign.overwrite) {
    throw Error(partial +
                " holds a partial scan: continue it with --resume, or pass --overwrite to start over");
  }
  return ScanJournal::create(partial, identity, campaign.spec, campaign.chunk_size);
}

} // namespace

int join_scan_team(int* argc, char*** argv, std::optional<ScanTeam>& team) {
  try {
    team.emplace(argc, argv);
  } catch (const Error& e) {
    print_error("scan_grid", e.what());
    return 1;
  }
  std::string arguments;
  for (int i = 1; i < *argc; ++i) arguments += std::string((*argv)[i]) + '\0';
  if (!team->agree(fnv1a(arguments.data(), arguments.size()))) {
    if (team->rank() == 0) print_error("scan_grid", "the MPI processes were given different arguments");
    return 1;
  }
  if (team->rank() != 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
  }
  return -1;
}

int run_scan_campaign(ScanTeam& team, const ScanCampaign& campaign, const Provenance& provenance,
                      ScanCampaignReport& report) {
  const bool lead = team.rank() == 0;
  // Until every process knows the setup is sound, an error ends each process alone; after it,
  // an error on one ends the whole team.
  bool setup = true;
  try {
    const ScanSpec& spec = campaign.spec;
    const std::string identity = scan_identity(spec, campaign.integrator, campaign.chunk_size);
    // The same configuration file read on every node.
    if (!team.agree(fnv1a(identity.data(), identity.size())))
      throw Error("the MPI processes read different configurations");
    ScanRun run{spec, campaign.integrator,
                0,    spec.grid.size(),
                0.0,  campaign.threads > 0 ? campaign.threads : detail::max_threads()};
    run.processes = team.size();
    const Chunking chunks{spec.grid.size(), campaign.chunk_size};

    std::optional<ScanJournal> journal;
    if (lead) {
      std::string problem;
      try {
        journal.emplace(open_journal(campaign, identity));
      } catch (const Error& e) {
        problem = e.what();
      }
      if (!team.broadcast(problem.empty())) throw Error(problem);
    } else if (!team.broadcast(true)) {
      return 1;
    }
    install_interrupt_handler();
    setup = false;
    if (!lead) return work(team, run, chunks);
    const int code = lead_scan(team, run, *journal, campaign, provenance, report.summary);
    report.run = run;
    return code;
  } catch (const Interrupted&) {
    std::fprintf(stderr,
                 "scan_grid: interrupted while writing %s; the partial scan %s.partial is whole: "
                 "--resume writes the file\n",
                 campaign.output.c_str(), campaign.output.c_str());
    if (!setup && team.size() > 1) team.abort(130);
    return 130;
  } catch (const Error& e) {
    print_error("scan_grid", e.what());
    if (!setup && team.size() > 1) team.abort(1);
    return 1;
  }
}

} // namespace slipwalk
