#pragma once
/// \file
/// The scan file (`scan.h5`): grid, per-configuration results and provenance in one HDF5 file
/// that h5py and xarray (netCDF-4) read with named dimensions. See README.md for its layout.
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include <slipwalk/scan.hpp>

#include <slipwalk/io/dataset.hpp>
#include <slipwalk/io/integrators.hpp>
#include <slipwalk/io/provenance.hpp>

namespace slipwalk {

/// The layout version this build writes and reads (root attribute `slipwalk_schema`).
inline constexpr std::int64_t kScanSchemaVersion = 1;

/// What a scan file holds besides the results: how they were made.
struct ScanRun {
  ScanSpec spec;
  Integrator integrator;
  std::int64_t begin = 0; ///< the index range computed, [begin, end)
  std::int64_t end = 0;
  double wall_seconds = 0.0;
  int threads = 1;   ///< OpenMP threads of each process
  int processes = 1; ///< MPI processes
};

/// One per-configuration variable of the scan file and of a scan's journal: its name and
/// attributes, its type, its extra dimension, and its array in ScanResults. The writers, the
/// journal and the reader all read kResultFields.
struct ResultField {
  enum class Per : std::int8_t { configuration, vlo, step };
  const char* name;
  const char* long_name;
  const char* units; ///< "" for a count or an enumeration
  FieldType type;
  Per per;                       ///< one a configuration, one a VLO (strides + 1), or one a step (strides)
  bool status;                   ///< an enumeration of Status, with CF flags
  void* (*data)(ScanResults& r); ///< the array's first element

  std::int64_t width(int strides) const; ///< values a configuration
  std::size_t element_size() const;      ///< [bytes]
};

extern const std::array<ResultField, 11> kResultFields;

/// The bytes of one configuration's results over kResultFields.
std::size_t record_bytes(int strides);

/// Appends the arrays of `r` to `out` in kResultFields' order (a journal's record, an MPI message).
void append_result_bytes(const ScanResults& r, std::string& out);

/// Sets the arrays of `r` from what append_result_bytes wrote; false if `size` is not theirs or
/// a status is outside its enumeration.
bool set_from_result_bytes(ScanResults& r, const char* bytes, std::size_t size);

/// The scan file without its per-configuration variables: the root attributes, the grid's
/// dimensions (the axes in kScanParameters' order, then vlo and step), y0_fraction and y0.
Dataset scan_layout(const ScanRun& run, const Provenance& provenance);

/// The scan file's whole content: the root attributes (the header with `provenance`, the
/// settings, the configuration text), the grid's dimensions and the variables. The
/// per-configuration variables refer to `results`' arrays, so it must not outlive them.
Dataset scan_dataset(const ScanRun& run, const ScanResults& results, const Provenance& provenance);

/// Writes scan_dataset(run, results, provenance) to `path` (a temporary name: see PendingOutput).
void write_scan_file(const std::string& path, const ScanRun& run, const ScanResults& results,
                     const Provenance& provenance);

/// A scan file written on disk as its results come, chunk by chunk in any order: memory
/// independent of the grid's size. Throws Error on a write failure (the file is then
/// incomplete: the caller removes it).
class ScanFileWriter {
 public:
  /// Creates `path` (a temporary name: see PendingOutput) with scan_layout(run, provenance), its
  /// results deflate-compressed or not: compressing costs about 15 % of a scan's CPU time and
  /// saves space mostly where runs failed, worth it for a file too large for memory.
  ScanFileWriter(const std::string& path, const ScanRun& run, const Provenance& provenance, bool compressed);
  ~ScanFileWriter();
  ScanFileWriter(const ScanFileWriter&) = delete;
  ScanFileWriter& operator=(const ScanFileWriter&) = delete;

  /// Writes the configurations of `r` (its slots are configurations r.first ...).
  void write(const ScanResults& r);
  /// Completes the file and syncs it to disk.
  void close();

 private:
  struct Streams;
  int strides_;
  std::unique_ptr<Streams> streams_;
};

/// A scan file read back.
struct ScanFile {
  ScanRun run;
  ScanResults results;
  std::string configuration; ///< the TOML text of the scan
};

namespace h5 {
class Reader;
}

/// A scan file open for reading, checked against itself, and read a range of configurations at
/// a time, so that a reader's memory need not grow with the grid (a scan is streamed to its
/// file for the same reason).
class ScanFileReader {
 public:
  /// Opens `path` and checks it; throws Error naming the first problem: not a scan file
  /// (missing, not HDF5, a partial scan's journal, a schema this build does not know), its
  /// `configuration` attribute invalid or disagreeing with the root attributes written from it
  /// (rules, model, dt, strides, survival test, ...) or with its coordinates (which must also be
  /// finite and monotonic), its run's attributes out of range, or its variables of other shapes.
  explicit ScanFileReader(const std::string& path);
  ~ScanFileReader();
  ScanFileReader(const ScanFileReader&) = delete;
  ScanFileReader& operator=(const ScanFileReader&) = delete;

  const ScanRun& run() const { return run_; }
  const std::string& configuration() const { return configuration_; }
  const std::string& path() const;
  std::int64_t size() const { return run_.spec.grid.size(); }

  /// Configurations [first, first + count), each checked against the scan's own bounds:
  /// statuses in their enumeration, strides completed in [0, strides] (all of them where the
  /// status is ok), touchdowns survived in [-1, survival steps], integrator steps not negative,
  /// and the VLO records of a configuration that completed its strides finite. Throws Error
  /// naming the configuration otherwise.
  ScanResults read(std::int64_t first, std::int64_t count) const;

 private:
  std::unique_ptr<const h5::Reader> file_;
  ScanRun run_;
  std::string configuration_;
};

/// Configurations a reader of a whole scan takes at a time: a few MiB of results.
inline constexpr std::int64_t kScanReadChunk = std::int64_t{1} << 15;

/// Calls `visit(results)` for every configuration of `file` in order, kScanReadChunk at a time.
template <class Visit>
void for_each_chunk(const ScanFileReader& file, Visit visit) {
  for (std::int64_t first = 0; first < file.size(); first += kScanReadChunk) {
    visit(file.read(first, std::min(kScanReadChunk, file.size() - first)));
  }
}

/// The whole of a scan file, read and checked by ScanFileReader: memory in proportion to its
/// grid (readers of large scans go chunk by chunk instead).
ScanFile read_scan_file(const std::string& path);

} // namespace slipwalk
