// HDF5 files as e2esim writes and reads them.
//
// Written: one dataset per probe, in the layout gwpy reads as a TimeSeries
// (gwpy.types.io.hdf5: TimeSeries.read(file, name) builds the series from
// the dataset and its attributes, so a dataset carries exactly gwpy's
// attribute names and nothing else):
//
//   /<probe name>   float64 (or float32 when asked: 7 significant digits,
//                   lossy, about a third of the size), one value per
//                   recorded step, chunked, shuffled and compressed (gzip
//                   unless asked otherwise: Compression), extended as the
//                   run goes
//     name          the probe's name                    (string)
//     channel       what it records, "sus.mirror.x"     (string)
//     unit          the port's unit, "" if none         (string)
//     x0, epoch     time of the first sample [s]        (float64, both 0)
//     dx            time between samples [s]            (float64: every/rate)
//
// The run's description goes on the root group (gwpy never reads it):
// e2esim, diagram, model, rate, duration, steps, seed, sets, parameters.
// Every HDF5 call is checked; a failure is a RunError naming the file.
#pragma once

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace e2e {

// How the probes' datasets are compressed (--compression): each after a
// byte shuffle of the doubles (sign and exponent apart from the mantissa).
//   gzip   deflate, level 1: HDF5's own, every reader has it (the default)
//   lz4    LZ4 (filter 32004, Debian's hdf5-filter-plugin): several times
//          faster, a little larger
//   blosc  Blosc with LZ4 (filter 32001, hdf5-filter-plugin-blosc-serial)
//   none   stored as they are
// A reader of lz4 or blosc files needs the plugin too: HDF5's tools and
// e2esim find Debian's on their own; h5py after `import hdf5plugin`.
enum class Compression { kGzip, kLz4, kBlosc, kNone };
// "gzip", "lz4", "blosc", "none"; false for another name.
bool ParseCompression(const std::string& name, Compression* out);
const char* CompressionName(Compression c);
// Throws RunError naming the package when this HDF5 cannot write `c`.
void RequireCompression(Compression c);

class Hdf5Writer {
 public:
  struct Series {
    std::string name, channel, unit;
    double dx = 1;
  };
  // Creates (truncates) `path` with one empty dataset per series, of
  // float64 values, or of float32 with `single` (a finite value beyond
  // float32's range is then an error, not an infinity).
  // `shown`: the name messages give the file (the output the user named,
  // when `path` is a temporary file renamed onto it at the end).
  Hdf5Writer(const std::string& path, const std::vector<Series>& series, bool single = false,
             const std::string& shown = "", Compression compression = Compression::kGzip);
  ~Hdf5Writer();  // closes without checking (use Close() for the result)
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  void RootText(const std::string& name, const std::string& value);
  void RootNumber(const std::string& name, double value);
  void RootInteger(const std::string& name, std::int64_t value);

  // Buffered; a full chunk goes to the writer threads, which compress and
  // write it while the run goes on (at most kQueue chunks wait: memory
  // stays bounded whatever the length of the run). With gzip or lz4, whole chunks
  // are shuffled and compressed by several threads at once (as HDF5's own
  // filters would: readers see no difference) and written in order; the
  // rest goes through HDF5's filters on one thread at a time. A write that
  // failed is thrown here, or by Flush or Close.
  void Append(size_t series, double value) {
    if (single_ && std::fabs(value) > kFloatMax && std::isfinite(value)) TooLarge(series, value);
    Buffer& b = buffers_[series];
    b.values.push_back(value);
    if (b.values.size() == b.until_boundary) Submit(series);
  }
  // A value of every series at once, for a run whose series all record at
  // every step: Row() gives the row to fill (series i at [i]), Commit()
  // appends it. Rows are kept in a block, turned into the series' buffers
  // at a time — the same file as Append on each, at a store per value
  // instead of a call. Not to be mixed with Append in one file.
  double* Row() {
    if (rows_.empty()) {
      // Blocks of 64 KiB in all: the caches keep one while it is spilled.
      const size_t n = std::max<size_t>(1, buffers_.size());
      row_block_ = std::max<size_t>(16, 8192 / n);
      rows_.resize(row_block_ * n);
    }
    return rows_.data() + row_fill_ * buffers_.size();
  }
  void Commit() {
    if (++row_fill_ == row_block_) SpillRows();
  }
  // Everything appended so far to the file, and the file to disk: a run
  // killed after this leaves a file that reads back to here.
  void Flush();
  void Close();

  static constexpr size_t kChunk = 16384;
  static constexpr size_t kQueue = 32;
  static constexpr double kFloatMax = 3.4028234663852886e38;

 private:
  struct Buffer {
    std::int64_t dataset = -1;
    std::vector<double> values;
    std::uint64_t submitted = 0;     // by the thread that appends
    size_t until_boundary = kChunk;  // values to the next chunk's boundary
    std::uint64_t written = 0;       // by the writing thread only, or with them idle
  };
  struct Job {
    size_t series;
    std::vector<double> values;
    std::uint64_t start = 0, order = 0;
    bool whole = false;                 // a whole chunk on its boundary, for gzip or lz4
    std::vector<unsigned char> packed;  // that chunk shuffled and deflated
  };
  void Submit(size_t series);
  void SpillRows();  // the rows so far into the series' buffers
  [[noreturn]] void TooLarge(size_t series, double value) const;
  void Drain();  // waits until every submitted chunk is written; rethrows a failure
  void WriteChunk(Job& job);
  void Writer();
  std::string path_;  // as messages name it (see the constructor)
  bool single_ = false;
  Compression compression_ = Compression::kGzip;  // gzip, lz4: whole chunks packed by e2esim
  std::vector<std::string> names_;
  std::int64_t file_ = -1;
  std::vector<Buffer> buffers_;
  std::vector<double> rows_;  // Row()'s rows, row-major
  size_t row_fill_ = 0, row_block_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> queue_;
  std::uint64_t next_order_ = 0, next_write_ = 0;
  int in_flight_ = 0;
  bool stop_ = false;
  std::exception_ptr failure_;
  std::vector<std::thread> writers_;
};

// A small file of named arrays: matrices (row-major, written as 2-D
// float64 datasets, rows × cols), lists of names (1-D string datasets) and
// numbers (root attributes). Throws RunError.
struct Hdf5Matrix {
  std::string name;
  size_t rows = 0, cols = 0;
  std::vector<double> values;  // row-major
};
// `shown`: the name messages give the file (the target a temporary file
// is renamed to), or "" for `path`.
void WriteHdf5Arrays(const std::string& path, const std::vector<Hdf5Matrix>& matrices,
                     const std::vector<std::pair<std::string, std::vector<std::string>>>& names,
                     const std::vector<std::pair<std::string, double>>& numbers,
                     const std::string& shown = "");

// Whether a file name asks for HDF5: it ends in .h5, .hdf5 or .hdf (any case).
bool HasHdf5Extension(const std::string& path);

// Whether the file starts with HDF5's signature.
bool IsHdf5File(const std::string& path);

// The attribute `attribute` of `dataset` as text (a number as %g, a string
// quoted), "" when there is none.
std::string ReadHdf5AttributeText(const std::string& path, const std::string& dataset,
                                  const std::string& attribute);

// A one-dimensional numeric dataset of an HDF5 file, as doubles; `dx` gets
// its "dx" attribute (seconds between samples) or 0 if it has none. Throws
// std::runtime_error with a message that names the file and dataset, and
// the datasets there are when the one asked for is missing.
// `first` > 0 reads only the first `first` samples (all of them when the
// dataset has fewer); `declared` gets how many the dataset has. A dataset
// larger than this machine's memory (a small file may declare 2^32 samples
// and store none) is refused rather than allocated.
std::vector<double> ReadHdf5Dataset(const std::string& path, const std::string& dataset,
                                    double* dx = nullptr, size_t first = 0,
                                    size_t* declared = nullptr);
// A numeric dataset of any rank, its values in row-major order.
std::vector<double> ReadHdf5Values(const std::string& path, const std::string& dataset);
std::vector<double> ReadHdf5Numbers(const std::string& path, const std::string& dataset, double* dx,
                                    bool any_rank, size_t first = 0, size_t* declared = nullptr);
// The names of the datasets in the file's root group, in name order.
// Throws std::runtime_error for a file it cannot read.
std::vector<std::string> ListHdf5Datasets(const std::string& path);
// A text attribute of the file's root group (a sweep's "status"), or ""
// where there is none. Throws std::runtime_error for a file it cannot read.
std::string ReadHdf5RootText(const std::string& path, const std::string& attribute);

}  // namespace e2e
