#include "engine/io/Hdf5Support.h"

#include <fcntl.h>
#include <libdeflate.h>
#include <lz4.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "engine/core/Error.h"

namespace e2e::hdf5 {

static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is a 64-bit integer");

void Quiet() {
  static const bool once = [] {
    H5dont_atexit();
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::string SystemReason() {
  const int e = errno;
  switch (e) {
    case ENOSPC:
    case EFBIG:
    case EDQUOT:
    case EROFS:
    case EIO:
    case EACCES:
    case EPERM:
      return std::string(": ") + std::strerror(e);
    default:
      return {};
  }
}

hid_t TextType() {
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

bool WriteTextAttribute(hid_t on, const char* name, const std::string& value) {
  if (H5Aexists(on, name) > 0 && H5Adelete(on, name) < 0) return false;
  const Handle type{TextType(), H5Tclose};
  const Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  const Handle attr{H5Acreate2(on, name, type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  const char* text = value.c_str();
  return attr.id >= 0 && H5Awrite(attr.id, type.id, &text) >= 0;
}

bool WriteNumberAttribute(hid_t on, const char* name, hid_t type, const void* value) {
  if (H5Aexists(on, name) > 0 && H5Adelete(on, name) < 0) return false;
  const Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  const Handle attr{H5Acreate2(on, name, type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  return attr.id >= 0 && H5Awrite(attr.id, type, value) >= 0;
}

void CloseWithoutWriting(hid_t file) {
  void* handle = nullptr;
  if (H5Fget_vfd_handle(file, H5P_DEFAULT, &handle) >= 0 && handle) {
    const int sink = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (sink >= 0) {
      ::dup2(sink, *static_cast<int*>(handle));  // the file's descriptor now writes nowhere
      ::close(sink);
    }
  }
  H5Fclose(file);
}

std::string ReadTextAttribute(hid_t on, const char* name) {
  if (H5Aexists(on, name) <= 0) return "";
  const Handle attr{H5Aopen(on, name, H5P_DEFAULT), H5Aclose};
  const Handle type{TextType(), H5Tclose};
  char* text = nullptr;
  if (attr.id < 0 || H5Aread(attr.id, type.id, &text) < 0 || !text) return "";
  std::string out = text;
  H5free_memory(text);
  return out;
}

long ReadLongAttribute(hid_t on, const char* name) {
  std::int64_t v = -1;
  if (H5Aexists(on, name) <= 0) return -1;
  const Handle attr{H5Aopen(on, name, H5P_DEFAULT), H5Aclose};
  if (attr.id < 0 || H5Aread(attr.id, H5T_NATIVE_INT64, &v) < 0) return -1;
  return static_cast<long>(v);
}

namespace {
constexpr H5Z_filter_t kLz4Filter = 32004;    // registered with The HDF Group
constexpr H5Z_filter_t kBloscFilter = 32001;  // likewise
}  // namespace

bool SetCompression(hid_t dcpl, Compression c) {
  if (c == Compression::kNone) return true;
  if (H5Pset_shuffle(dcpl) < 0) return false;
  switch (c) {
    case Compression::kGzip:
      return H5Pset_deflate(dcpl, 1) >= 0;
    case Compression::kLz4: {
      const unsigned block = 0;  // the plugin's default block (1 GiB: the chunk whole)
      return H5Pset_filter(dcpl, kLz4Filter, H5Z_FLAG_MANDATORY, 1, &block) >= 0;
    }
    case Compression::kBlosc: {
      // The first four are the plugin's own (version, type size, chunk
      // size), then level 5, the plugin's shuffle off (HDF5's is on),
      // compressor 1: LZ4.
      const unsigned values[7] = {0, 0, 0, 0, 5, 0, 1};
      return H5Pset_filter(dcpl, kBloscFilter, H5Z_FLAG_MANDATORY, 7, values) >= 0;
    }
    case Compression::kNone:
      break;
  }
  return true;
}

namespace {
// HDF5's shuffle of a little-endian dataset: byte j of value i (j counted
// from the least significant) at j·chunk + i, on a machine of either order.
template <typename T, typename Bits>
void ShuffleOneByOne(const double* values, size_t from, size_t n, size_t chunk,
                     unsigned char* shuffled) {
  static_assert(sizeof(T) == sizeof(Bits));
  for (size_t i = from; i < n; ++i) {
    const T v = static_cast<T>(values[i]);
    Bits bits;
    std::memcpy(&bits, &v, sizeof(T));
    for (size_t j = 0; j < sizeof(T); ++j)
      shuffled[j * chunk + i] = static_cast<unsigned char>(bits >> (8 * j));
  }
}

// The same, a group of as many values as a value has bytes at a time: the
// group is a square of bytes (value i's byte j at row i, column j),
// transposed in place in words by swapping ever larger blocks across the
// diagonal, so that word j holds byte j of every value of the group — the
// run of plane j — and is stored whole.
template <typename T, typename Bits>
void Shuffle(const double* values, size_t n, size_t chunk, unsigned char* shuffled) {
  constexpr size_t kSize = sizeof(T);
  size_t i = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  for (; i + kSize <= n; i += kSize) {
    Bits w[kSize];
    for (size_t r = 0; r < kSize; ++r) {
      const T v = static_cast<T>(values[i + r]);
      std::memcpy(&w[r], &v, kSize);
    }
    // Blocks of `width` bytes: rows r and r + rows swap their blocks above
    // and below the diagonal.
    for (size_t width = 1, rows = 1; width < kSize; width *= 2, rows *= 2) {
      Bits mask = 0;  // the lower block of each pair of blocks in a word
      for (size_t b = 0; b < kSize; b += 2 * width)
        mask |= ((Bits{1} << (8 * width)) - 1) << (8 * b);
      for (size_t r = 0; r < kSize; ++r) {
        if (r & rows) continue;
        const Bits t = ((w[r] >> (8 * width)) ^ w[r + rows]) & mask;
        w[r + rows] ^= t;
        w[r] ^= t << (8 * width);
      }
    }
    for (size_t j = 0; j < kSize; ++j) std::memcpy(shuffled + j * chunk + i, &w[j], kSize);
  }
#endif
  ShuffleOneByOne<T, Bits>(values, i, n, chunk, shuffled);
}
}  // namespace

// The LZ4 plugin's chunk (filter 32004): the chunk's size in bytes (8,
// big-endian), the block size (4, big-endian; one block: the chunk), then
// each block's compressed size (4, big-endian) and its LZ4 block, or the
// block as it is when LZ4 would not make it smaller (its size then the
// block's).
static std::vector<unsigned char> Lz4Chunk(const unsigned char* in, size_t bytes) {
  if (bytes > static_cast<size_t>(LZ4_MAX_INPUT_SIZE))
    throw RunError("cannot compress a chunk of HDF5 output with LZ4 (too large)");
  const int size = static_cast<int>(bytes);
  thread_local std::vector<unsigned char> out;  // kept, as ShuffleAndPack's buffers
  out.resize(std::max(out.size(), 16 + static_cast<size_t>(LZ4_compressBound(size))));
  auto big_endian = [&](size_t at, std::uint64_t v, int width) {
    for (int b = 0; b < width; ++b)
      out[at + b] = static_cast<unsigned char>(v >> (8 * (width - 1 - b)));
  };
  big_endian(0, bytes, 8);
  big_endian(8, bytes, 4);
  int packed = LZ4_compress_default(reinterpret_cast<const char*>(in),
                                    reinterpret_cast<char*>(out.data() + 16), size,
                                    static_cast<int>(out.size() - 16));
  if (packed <= 0) throw RunError("cannot compress a chunk of HDF5 output with LZ4");
  if (packed >= size) {
    std::memcpy(out.data() + 16, in, bytes);
    packed = size;
  }
  big_endian(12, static_cast<std::uint64_t>(packed), 4);
  return std::vector<unsigned char>(out.begin(), out.begin() + 16 + packed);
}

std::vector<unsigned char> ShuffleAndPack(const double* values, size_t n, size_t chunk, bool single,
                                          Compression c) {
  if (!PacksChunks(c)) throw std::logic_error("ShuffleAndPack: not a codec it packs");
  const size_t size = single ? sizeof(float) : sizeof(double), bytes = chunk * size;
  // This thread's buffers, kept between chunks (a chunk's worth each: new
  // ones would be zeroed and paged in every time).
  thread_local std::vector<unsigned char> shuffled, packed;
  if (shuffled.size() < bytes) shuffled.resize(bytes);
  if (n < chunk)  // the chunk's rest: zeros, byte plane by byte plane
    for (size_t j = 0; j < size; ++j) std::memset(shuffled.data() + j * chunk + n, 0, chunk - n);
  if (single)
    Shuffle<float, std::uint32_t>(values, n, chunk, shuffled.data());
  else
    Shuffle<double, std::uint64_t>(values, n, chunk, shuffled.data());
  if (c == Compression::kLz4) return Lz4Chunk(shuffled.data(), bytes);
  // One compressor per thread (libdeflate's is not shared between threads);
  // level 1, as HDF5's own deflate filter is set (H5Pset_deflate above).
  struct Free {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
  };
  thread_local const std::unique_ptr<libdeflate_compressor, Free> compressor(
      libdeflate_alloc_compressor(1));
  if (!compressor) throw RunError("cannot deflate a chunk of HDF5 output (out of memory)");
  const size_t bound = libdeflate_zlib_compress_bound(compressor.get(), bytes);
  if (packed.size() < bound) packed.resize(bound);
  const size_t length =
      libdeflate_zlib_compress(compressor.get(), shuffled.data(), bytes, packed.data(), bound);
  if (length == 0) throw RunError("cannot deflate a chunk of HDF5 output");
  return std::vector<unsigned char>(packed.begin(), packed.begin() + length);
}

}  // namespace e2e::hdf5
