// Fuzz target: a scan's journal (`<output>.partial`, scan_journal.hpp) as --resume opens it and
// the final file's assembly reads it back: the input is the journal. The identity it is opened
// with is the one its own header names (where that header is readable at all), so that the
// fuzzer reaches the records rather than stopping at an identity that differs; the records are
// those of a fixed grid of 12 configurations in chunks of 5.
#include <cstdint>
#include <cstring>
#include <fstream>

#include <slipwalk/io/error.hpp>
#include <slipwalk/io/scan_journal.hpp>
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace slipwalk;
  const std::string path = fuzz::scratch("input.partial");
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  ScanSpec spec;
  spec.grid.energy = {820.0, 840.0, 2};
  spec.grid.alpha = {1.1, 1.2, 2};
  spec.grid.y0_fraction = {0.0, 1.0, 3};
  std::string identity = "?";
  constexpr std::size_t kHeader = 22 + 8; // the magic line and the identity's length
  if (size >= kHeader) {
    std::uint64_t length = 0;
    std::memcpy(&length, data + 22, sizeof length);
    if (length <= size - kHeader) identity.assign(reinterpret_cast<const char*>(data) + kHeader, length);
  }
  try {
    const ScanJournal journal = ScanJournal::open(path, identity, spec, 5);
    for (std::int64_t c = 0; c < journal.chunking().count(); ++c) {
      if (!journal.done(c)) continue;
      ScanResults r(spec, journal.chunking().begin(c),
                    journal.chunking().end(c) - journal.chunking().begin(c));
      journal.read(c, r);
    }
  } catch (const Error&) {
  }
  return 0;
}
