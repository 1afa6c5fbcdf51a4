// Fuzz target: the records of a scan's journal (`<output>.partial`, scan_journal.hpp) as
// --resume opens it, the final file's assembly reads it back and its summary counts it. The
// harness writes the journal: a whole header of the identity it is opened with, then a record
// for each piece of the input, one byte the chunk's index (one past the last: out of range)
// and then the payload's bytes, with the length and checksum the journal writes, so that every
// record gets past the checksum to the checks of its values; an input that ends inside a
// payload leaves that record torn. The grid is 12 configurations in chunks of 5.
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/scan_file.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "fuzz_support.hpp"

namespace {

void put(std::string& out, std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), sizeof v); }

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipwalk;
  ScanSpec spec;
  spec.grid.energy = {820.0, 840.0, 2};
  spec.grid.alpha = {1.1, 1.2, 2};
  spec.grid.y0_fraction = {0.0, 1.0, 3};
  const Chunking chunks{spec.grid.size(), 5};
  const std::string identity = "version fuzz\nchunk_size 5\n";
  std::string journal = "SLIPWALK PARTIAL SCAN\n";
  put(journal, identity.size());
  journal += identity;
  put(journal, fnv1a(identity.data(), identity.size()));
  for (std::size_t at = 0; at < size;) {
    const std::uint64_t chunk = data[at++] % std::uint64_t(chunks.count() + 1);
    const std::int64_t c = std::int64_t(chunk) < chunks.count() ? std::int64_t(chunk) : 0;
    const std::size_t bytes = record_bytes(spec.strides) * std::size_t(chunks.end(c) - chunks.begin(c));
    const std::size_t taken = std::min(bytes, size - at);
    journal += "SWCHUNK1";
    put(journal, chunk);
    put(journal, bytes);
    journal.append(reinterpret_cast<const char*>(data) + at, taken);
    if (taken == bytes) put(journal, fnv1a(data + at, bytes, fnv1a(&chunk, 8)));
    at += taken;
  }
  const std::string path = fuzz::scratch("input.partial");
  std::ofstream(path, std::ios::binary | std::ios::trunc) << journal;
  try {
    const ScanJournal j = ScanJournal::open(path, identity, spec, 5);
    ScanSummary summary = summarize(spec, ScanResults(spec, 0, 0));
    for (std::int64_t c = 0; c < chunks.count(); ++c) {
      if (!j.done(c)) continue;
      ScanResults r(spec, chunks.begin(c), chunks.end(c) - chunks.begin(c));
      j.read(c, r);
      add_to_summary(summary, r);
    }
  } catch (const Error&) {
  }
  return 0;
}
