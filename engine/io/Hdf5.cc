#include "engine/io/Hdf5.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "engine/core/Error.h"
#include "engine/core/Machine.h"
#include "engine/io/Hdf5Support.h"
#include "engine/io/ReadFile.h"

namespace e2e {

using hdf5::Handle;
using hdf5::Quiet;
using hdf5::TextType;
using hdf5::WriteNumberAttribute;
using hdf5::WriteTextAttribute;

bool ParseCompression(const std::string& name, Compression* out) {
  for (Compression c :
       {Compression::kGzip, Compression::kLz4, Compression::kBlosc, Compression::kNone})
    if (name == CompressionName(c)) {
      *out = c;
      return true;
    }
  return false;
}

const char* CompressionName(Compression c) {
  switch (c) {
    case Compression::kGzip:
      return "gzip";
    case Compression::kLz4:
      return "lz4";
    case Compression::kBlosc:
      return "blosc";
    case Compression::kNone:
      return "none";
  }
  return "?";
}

void RequireCompression(Compression c) {
  Quiet();
  const char* package = c == Compression::kLz4     ? "hdf5-filter-plugin"
                        : c == Compression::kBlosc ? "hdf5-filter-plugin-blosc-serial"
                                                   : nullptr;
  if (!package) return;
  const H5Z_filter_t id = c == Compression::kLz4 ? 32004 : 32001;
  unsigned config = 0;
  if (H5Zfilter_avail(id) <= 0 || H5Zget_filter_info(id, &config) < 0 ||
      !(config & H5Z_FILTER_CONFIG_ENCODE_ENABLED))
    throw RunError(fmt::format(
        "the {} compression: this HDF5 has no {} filter (filter {}); install Debian's {} (HDF5 "
        "finds its plugins in /usr/lib/<arch>/hdf5/serial/plugins, or where HDF5_PLUGIN_PATH "
        "says)",
        CompressionName(c), c == Compression::kLz4 ? "LZ4" : "Blosc", id, package));
}

// Why a dataset's filters cannot decode it: the first filter this HDF5
// lacks, with the Debian package that brings it; "" when none is missing.
static std::string MissingFilter(hid_t dataset) {
  const Handle plist{H5Dget_create_plist(dataset), H5Pclose};
  if (plist.id < 0) return "";
  const int n = H5Pget_nfilters(plist.id);
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0, config = 0;
    size_t nvalues = 0;
    char name[128] = {};
    const H5Z_filter_t id = H5Pget_filter2(plist.id, static_cast<unsigned>(i), &flags, &nvalues,
                                           nullptr, sizeof name, name, &config);
    if (id < 0 || H5Zfilter_avail(id) > 0) continue;
    const char* package = id == 32004   ? "hdf5-filter-plugin"
                          : id == 32001 ? "hdf5-filter-plugin-blosc-serial"
                                        : nullptr;
    const std::string called = id == 32004 ? "LZ4" : id == 32001 ? "Blosc" : name;
    return fmt::format(
        "it is compressed with the {} filter (filter {}), which this HDF5 does not have; {}(HDF5 "
        "finds its plugins in /usr/lib/<arch>/hdf5/serial/plugins, or where HDF5_PLUGIN_PATH "
        "says)",
        called.empty() ? "unnamed" : called, id,
        package ? fmt::format("install Debian's {} ", package) : std::string());
  }
  return "";
}

Hdf5Writer::Hdf5Writer(const std::string& path, const std::vector<Series>& series, bool single,
                       const std::string& shown, Compression compression)
    : path_(shown.empty() ? path : shown), single_(single) {
  for (const Series& s : series) names_.push_back(s.name);
  Quiet();
  RequireCompression(compression);
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0) throw RunError("cannot create the HDF5 file '" + path + "'");
  buffers_.resize(series.size());
  for (size_t i = 0; i < series.size(); ++i) {
    const Series& s = series[i];
    const hsize_t zero = 0, unlimited = H5S_UNLIMITED, chunk = kChunk;
    const Handle space{H5Screate_simple(1, &zero, &unlimited), H5Sclose};
    const Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
    // Shuffle groups the bytes of the doubles (sign and exponent apart from
    // the low mantissa), which is what lets the codec compress them.
    bool ok = space.id >= 0 && dcpl.id >= 0 && H5Pset_chunk(dcpl.id, 1, &chunk) >= 0 &&
              hdf5::SetCompression(dcpl.id, compression);
    const Handle lcpl{H5Pcreate(H5P_LINK_CREATE), H5Pclose};
    ok = ok && H5Pset_char_encoding(lcpl.id, H5T_CSET_UTF8) >= 0;
    if (ok)
      buffers_[i].dataset =
          H5Dcreate2(file_, s.name.c_str(), single ? H5T_IEEE_F32LE : H5T_IEEE_F64LE, space.id,
                     lcpl.id, dcpl.id, H5P_DEFAULT);
    ok = ok && buffers_[i].dataset >= 0;
    const double x0 = 0;
    ok = ok && WriteTextAttribute(buffers_[i].dataset, "name", s.name) &&
         WriteTextAttribute(buffers_[i].dataset, "channel", s.channel) &&
         WriteTextAttribute(buffers_[i].dataset, "unit", s.unit) &&
         WriteNumberAttribute(buffers_[i].dataset, "x0", H5T_NATIVE_DOUBLE, &x0) &&
         WriteNumberAttribute(buffers_[i].dataset, "epoch", H5T_NATIVE_DOUBLE, &x0) &&
         WriteNumberAttribute(buffers_[i].dataset, "dx", H5T_NATIVE_DOUBLE, &s.dx);
    if (!ok) throw RunError("cannot create the dataset '" + s.name + "' in '" + path + "'");
    buffers_[i].values.reserve(kChunk);
  }
  // Whole chunks of gzip and lz4 are packed by the writer threads
  // themselves (hdf5::ShuffleAndPack): deflate on as many threads as the
  // machine has cores; LZ4 keeps up with a run on one (measured: more
  // threads only take the run's core from it).
  compression_ = compression;
  const unsigned cores = std::max(1u, std::min(8u, std::thread::hardware_concurrency()));
  const unsigned threads = compression == Compression::kGzip ? cores : 1;
  for (unsigned t = 0; t < threads; ++t) writers_.emplace_back([this] { Writer(); });
}

void Hdf5Writer::TooLarge(size_t series, double value) const {
  throw RunError(
      fmt::format("probe '{}' reached {:g}, beyond the range of float32 (--float32); "
                  "'{}' is incomplete",
                  names_[series], value, path_));
}

Hdf5Writer::~Hdf5Writer() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  for (std::thread& w : writers_)
    if (w.joinable()) w.join();
  for (Buffer& b : buffers_)
    if (b.dataset >= 0) H5Dclose(b.dataset);
  if (file_ >= 0) H5Fclose(file_);
}

void Hdf5Writer::RootText(const std::string& name, const std::string& value) {
  Drain();  // HDF5 is called from one thread at a time
  if (!WriteTextAttribute(file_, name.c_str(), value))
    throw RunError("cannot write the attribute '" + name + "' to '" + path_ + "'");
}
void Hdf5Writer::RootNumber(const std::string& name, double value) {
  Drain();
  if (!WriteNumberAttribute(file_, name.c_str(), H5T_NATIVE_DOUBLE, &value))
    throw RunError("cannot write the attribute '" + name + "' to '" + path_ + "'");
}
void Hdf5Writer::RootInteger(const std::string& name, std::int64_t value) {
  Drain();
  if (!WriteNumberAttribute(file_, name.c_str(), H5T_NATIVE_INT64, &value))
    throw RunError("cannot write the attribute '" + name + "' to '" + path_ + "'");
}

// The writing threads: each takes the oldest chunk waiting, deflates it if
// it is a whole one (gzip, lz4), and writes it when every chunk before it is
// written — so HDF5 is called by one thread at a time, in the order of the
// chunks; the others call it only with the queue drained and these idle.
void Hdf5Writer::Writer() {
  // A thread-safe HDF5 keeps an error stack per thread: this one's, too, is
  // not printed (the failure is reported as one message).
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) {  // stopping, nothing left
      H5Eclear2(H5E_DEFAULT);
      return;
    }
    Job job = std::move(queue_.front());
    queue_.pop_front();
    ++in_flight_;
    changed_.notify_all();  // room in the queue
    lock.unlock();
    std::exception_ptr failed;
    try {
      if (job.whole)
        job.packed = hdf5::ShuffleAndPack(job.values.data(), kChunk, kChunk, single_, compression_);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    changed_.wait(lock, [&] { return next_write_ == job.order; });
    const bool skip = failure_ || failed;
    lock.unlock();
    if (!skip) {
      try {
        WriteChunk(job);
      } catch (...) {
        failed = std::current_exception();
        // A thread-safe HDF5 keeps this thread's error stack until this
        // thread's next call: cleared now, the thread may write no more.
        H5Eclear2(H5E_DEFAULT);
      }
    }
    lock.lock();
    ++next_write_;
    --in_flight_;
    if (failed && !failure_) failure_ = failed;
    changed_.notify_all();
  }
}

void Hdf5Writer::Submit(size_t series) {
  Buffer& b = buffers_[series];
  Job job;
  job.series = series;
  job.values.reserve(kChunk);
  job.values.swap(b.values);
  job.start = b.submitted;
  job.whole =
      hdf5::PacksChunks(compression_) && job.start % kChunk == 0 && job.values.size() == kChunk;
  b.submitted += job.values.size();
  b.until_boundary = kChunk - b.submitted % kChunk;
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.size() < kQueue || failure_; });
  if (failure_) std::rethrow_exception(failure_);
  job.order = next_order_++;
  queue_.push_back(std::move(job));
  changed_.notify_all();
}

void Hdf5Writer::SpillRows() {
  const size_t n = buffers_.size();
  for (size_t i = 0; i < n; ++i) {
    Buffer& b = buffers_[i];
    for (size_t r = 0; r < row_fill_;) {
      const size_t take = std::min(row_fill_ - r, b.until_boundary - b.values.size());
      const double* v = rows_.data() + r * n + i;
      if (single_)
        for (size_t k = 0; k < take; ++k)
          if (std::fabs(v[k * n]) > kFloatMax && std::isfinite(v[k * n])) TooLarge(i, v[k * n]);
      const size_t at = b.values.size();
      b.values.resize(at + take);
      double* out = b.values.data() + at;
      for (size_t k = 0; k < take; ++k) out[k] = v[k * n];
      r += take;
      if (b.values.size() == b.until_boundary) Submit(i);
    }
  }
  row_fill_ = 0;
}

void Hdf5Writer::Drain() {
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return (queue_.empty() && in_flight_ == 0) || failure_; });
  if (failure_) std::rethrow_exception(failure_);
}

void Hdf5Writer::WriteChunk(Job& job) {
  Buffer& b = buffers_[job.series];
  const std::vector<double>& values = job.values;
  if (values.empty()) return;
  const hsize_t start = b.written, count = values.size(), size = start + count;
  bool ok = start == job.start && H5Dset_extent(b.dataset, &size) >= 0;
  if (ok && job.whole) {
    // Stored as HDF5 would have filtered it (filter mask 0: both applied).
    ok = H5Dwrite_chunk(b.dataset, H5P_DEFAULT, 0, &start, job.packed.size(), job.packed.data()) >=
         0;
  } else if (ok) {
    const Handle file_space{H5Dget_space(b.dataset), H5Sclose};
    const Handle memory{H5Screate_simple(1, &count, nullptr), H5Sclose};
    ok =
        file_space.id >= 0 && memory.id >= 0 &&
        H5Sselect_hyperslab(file_space.id, H5S_SELECT_SET, &start, nullptr, &count, nullptr) >= 0 &&
        H5Dwrite(b.dataset, H5T_NATIVE_DOUBLE, memory.id, file_space.id, H5P_DEFAULT,
                 values.data()) >= 0;
  }
  if (!ok) throw RunError("cannot write to '" + path_ + "'" + hdf5::SystemReason());
  b.written = size;
}

void Hdf5Writer::Flush() {
  if (row_fill_ > 0) SpillRows();
  for (size_t i = 0; i < buffers_.size(); ++i)
    if (!buffers_[i].values.empty()) Submit(i);
  Drain();
  if (H5Fflush(file_, H5F_SCOPE_GLOBAL) < 0)
    throw RunError("cannot write to '" + path_ + "'" + hdf5::SystemReason());
}

void Hdf5Writer::Close() {
  Flush();
  bool ok = true;
  for (Buffer& b : buffers_) {
    ok &= H5Dclose(b.dataset) >= 0;
    b.dataset = -1;
  }
  ok &= H5Fclose(file_) >= 0;
  file_ = -1;
  if (!ok) throw RunError("cannot close '" + path_ + "'" + hdf5::SystemReason());
}

void WriteHdf5Arrays(const std::string& path, const std::vector<Hdf5Matrix>& matrices,
                     const std::vector<std::pair<std::string, std::vector<std::string>>>& names,
                     const std::vector<std::pair<std::string, double>>& numbers,
                     const std::string& shown) {
  Quiet();
  const std::string named = shown.empty() ? path : shown;
  const Handle file{H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
  if (file.id < 0)
    throw RunError("cannot create the HDF5 file '" + named + "'" + hdf5::SystemReason());
  bool ok = true;
  for (const Hdf5Matrix& m : matrices) {
    const hsize_t dims[2] = {m.rows, m.cols};
    const Handle space{H5Screate_simple(2, dims, nullptr), H5Sclose};
    const Handle d{H5Dcreate2(file.id, m.name.c_str(), H5T_IEEE_F64LE, space.id, H5P_DEFAULT,
                              H5P_DEFAULT, H5P_DEFAULT),
                   H5Dclose};
    ok = ok && d.id >= 0 &&
         (m.values.empty() ||
          H5Dwrite(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, m.values.data()) >= 0);
  }
  for (const auto& [name, list] : names) {
    const hsize_t n = list.size();
    const Handle type{TextType(), H5Tclose};
    const Handle space{H5Screate_simple(1, &n, nullptr), H5Sclose};
    const Handle d{
        H5Dcreate2(file.id, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose};
    std::vector<const char*> texts;
    for (const std::string& t : list) texts.push_back(t.c_str());
    ok = ok && d.id >= 0 &&
         (texts.empty() ||
          H5Dwrite(d.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data()) >= 0);
  }
  for (const auto& [name, v] : numbers)
    ok = ok && WriteNumberAttribute(file.id, name.c_str(), H5T_NATIVE_DOUBLE, &v);
  ok = ok && H5Fflush(file.id, H5F_SCOPE_GLOBAL) >= 0;
  if (!ok) throw RunError("cannot write '" + named + "'" + hdf5::SystemReason());
}

namespace {

// `path` opened to read, after the confinement of reads (ReadFile.h).
hid_t OpenToRead(const std::string& path) {
  try {
    CheckReadable(path, {});
  } catch (const DiagramError& e) {
    throw std::runtime_error(e.message());
  }
  return H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
}

// When reads are confined: `name` reached through hard links only, and its
// data stored in the file itself (no external storage, no virtual dataset),
// so that reading it reads no other file. Checked before anything follows
// the links.
void CheckSelfContained(hid_t file, const std::string& path, const std::string& name) {
  if (ReadableFolders().empty()) return;
  const auto refuse = [&](const std::string& why) {
    throw std::runtime_error("'" + name + "' in '" + path + "' " + why +
                             ": not read here (only what the file itself holds)");
  };
  for (std::size_t slash = name.find('/', 1);; slash = name.find('/', slash + 1)) {
    const std::string prefix = name.substr(0, slash);
    if (!prefix.empty() && prefix != "/") {
      if (H5Lexists(file, prefix.c_str(), H5P_DEFAULT) <= 0) return;  // reported by the caller
      H5L_info_t info;
      if (H5Lget_info(file, prefix.c_str(), &info, H5P_DEFAULT) < 0 || info.type != H5L_TYPE_HARD)
        refuse("is reached through a soft or external link");
    }
    if (slash == std::string::npos) break;
  }
  const Handle d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) return;
  const Handle dcpl{H5Dget_create_plist(d.id), H5Pclose};
  if (dcpl.id < 0 || H5Pget_external_count(dcpl.id) != 0 || H5Pget_layout(dcpl.id) == H5D_VIRTUAL)
    refuse("keeps its data in other files (external storage or a virtual dataset)");
}

}  // namespace

bool HasHdf5Extension(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot == std::string::npos) return false;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext == "h5" || ext == "hdf5" || ext == "hdf";
}

bool IsHdf5File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  in.read(head, 8);
  return in.gcount() == 8 && std::memcmp(head, "\x89HDF\r\n\x1a\n", 8) == 0;
}

std::string ReadHdf5AttributeText(const std::string& path, const std::string& dataset,
                                  const std::string& attribute) {
  Quiet();
  const Handle file{OpenToRead(path), H5Fclose};
  if (file.id < 0 || H5Lexists(file.id, dataset.c_str(), H5P_DEFAULT) <= 0) return "";
  const Handle d{H5Dopen2(file.id, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0 || H5Aexists(d.id, attribute.c_str()) <= 0) return "";
  const Handle a{H5Aopen(d.id, attribute.c_str(), H5P_DEFAULT), H5Aclose};
  const Handle type{H5Aget_type(a.id), H5Tclose};
  const Handle space{H5Aget_space(a.id), H5Sclose};
  const H5T_class_t cls = type.id >= 0 ? H5Tget_class(type.id) : H5T_NO_CLASS;
  if ((cls == H5T_FLOAT || cls == H5T_INTEGER) && H5Sget_simple_extent_npoints(space.id) == 1) {
    double v = 0;
    if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) >= 0) return fmt::format("{:g}", v);
  }
  if (cls == H5T_STRING) return "a text (" + hdf5::ReadTextAttribute(d.id, attribute.c_str()) + ")";
  return "not a number";
}

std::vector<double> ReadHdf5Dataset(const std::string& path, const std::string& dataset, double* dx,
                                    size_t first, size_t* declared) {
  return ReadHdf5Numbers(path, dataset, dx, false, first, declared);
}

std::vector<double> ReadHdf5Values(const std::string& path, const std::string& dataset) {
  return ReadHdf5Numbers(path, dataset, nullptr, true);
}

std::vector<std::string> ListHdf5Datasets(const std::string& path) {
  Quiet();
  const Handle file{OpenToRead(path), H5Fclose};
  if (file.id < 0) throw std::runtime_error("'" + path + "' is not a readable HDF5 file");
  std::vector<std::string> names;
  // Hard links only: an external or soft link is not followed to look.
  H5Literate(
      file.id, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t group, const char* name, const H5L_info_t* link, void* out) -> herr_t {
        if (link->type != H5L_TYPE_HARD) return 0;
        H5O_info_t info;
        if (H5Oget_info_by_name(group, name, &info, H5P_DEFAULT) >= 0 &&
            info.type == H5O_TYPE_DATASET)
          static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

std::string ReadHdf5RootText(const std::string& path, const std::string& attribute) {
  Quiet();
  const Handle file{OpenToRead(path), H5Fclose};
  if (file.id < 0) throw std::runtime_error("'" + path + "' is not a readable HDF5 file");
  return hdf5::ReadTextAttribute(file.id, attribute.c_str());
}

std::vector<double> ReadHdf5Numbers(const std::string& path, const std::string& dataset, double* dx,
                                    bool any_rank, size_t first, size_t* declared) {
  Quiet();
  const Handle file{OpenToRead(path), H5Fclose};
  if (file.id < 0) throw std::runtime_error("'" + path + "' is not a readable HDF5 file");
  if (!dataset.empty()) CheckSelfContained(file.id, path, dataset);
  if (dataset.empty() || H5Lexists(file.id, dataset.c_str(), H5P_DEFAULT) <= 0 ||
      H5Oexists_by_name(file.id, dataset.c_str(), H5P_DEFAULT) <= 0) {
    std::string names;
    H5Literate(
        file.id, H5_INDEX_NAME, H5_ITER_INC, nullptr,
        [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
          auto* s = static_cast<std::string*>(out);
          if (s->size() < 400) *s += (s->empty() ? "" : ", ") + std::string(name);
          return 0;
        },
        &names);
    throw std::runtime_error("'" + path + "' has no dataset '" + dataset +
                             "' (it has: " + (names.empty() ? "none" : names) + ")");
  }
  const Handle d{H5Dopen2(file.id, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) throw std::runtime_error("'" + dataset + "' in '" + path + "' is not a dataset");
  const Handle space{H5Dget_space(d.id), H5Sclose};
  const Handle type{H5Dget_type(d.id), H5Tclose};
  const int rank = space.id >= 0 ? H5Sget_simple_extent_ndims(space.id) : -1;
  const H5T_class_t cls = type.id >= 0 ? H5Tget_class(type.id) : H5T_NO_CLASS;
  if ((rank != 1 && !(any_rank && rank >= 0)) || (cls != H5T_FLOAT && cls != H5T_INTEGER))
    throw std::runtime_error("the dataset '" + dataset + "' in '" + path +
                             "' is not a one-dimensional series of numbers");
  const hsize_t all = static_cast<hsize_t>(H5Sget_simple_extent_npoints(space.id));
  if (declared) *declared = static_cast<size_t>(all);
  const hsize_t n = first > 0 && rank == 1 ? std::min<hsize_t>(all, first) : all;
  const double memory = MachineMemoryBytes();
  if (static_cast<double>(n) * sizeof(double) > memory)
    throw std::runtime_error(fmt::format(
        "the dataset '{}' of '{}' has {} samples ({:.3g} GB as doubles), more than this "
        "machine's memory ({:.3g} GB)",
        dataset, path, n, static_cast<double>(n) * 8e-9, memory * 1e-9));
  std::vector<double> values(n);
  bool read = true;
  if (n > 0 && n == all) {
    read = H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0;
  } else if (n > 0) {  // the first n samples
    const hsize_t start = 0;
    const Handle memory_space{H5Screate_simple(1, &n, nullptr), H5Sclose};
    read = H5Sselect_hyperslab(space.id, H5S_SELECT_SET, &start, nullptr, &n, nullptr) >= 0 &&
           H5Dread(d.id, H5T_NATIVE_DOUBLE, memory_space.id, space.id, H5P_DEFAULT,
                   values.data()) >= 0;
  }
  if (!read) {
    const std::string missing = MissingFilter(d.id);
    throw std::runtime_error("cannot read the dataset '" + dataset + "' of '" + path + "'" +
                             (missing.empty() ? "" : ": " + missing));
  }
  if (dx) {
    *dx = 0;
    if (H5Aexists(d.id, "dx") > 0) {
      const Handle a{H5Aopen(d.id, "dx", H5P_DEFAULT), H5Aclose};
      const Handle as{H5Aget_space(a.id), H5Sclose};
      double v = 0;
      if (a.id >= 0 && H5Sget_simple_extent_npoints(as.id) == 1 &&
          H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) >= 0)
        *dx = v;
    }
  }
  return values;
}

}  // namespace e2e
