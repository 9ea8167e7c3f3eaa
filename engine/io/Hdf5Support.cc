#include "engine/io/Hdf5Support.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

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

std::vector<unsigned char> ShuffleAndDeflate(const double* values, size_t n, size_t chunk) {
  const size_t bytes = chunk * sizeof(double);
  std::vector<unsigned char> shuffled(bytes, 0);
  const auto* in = reinterpret_cast<const unsigned char*>(values);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < sizeof(double); ++j)
      shuffled[j * chunk + i] = in[i * sizeof(double) + j];
  uLongf size = compressBound(static_cast<uLong>(bytes));
  std::vector<unsigned char> out(size);
  if (compress2(out.data(), &size, shuffled.data(), static_cast<uLong>(bytes), 1) != Z_OK)
    throw RunError("cannot deflate a chunk of HDF5 output (out of memory)");
  out.resize(size);
  return out;
}

}  // namespace e2e::hdf5
