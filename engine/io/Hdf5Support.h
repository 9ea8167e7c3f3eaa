// What the HDF5 writers (engine/io/Hdf5.cc, engine/sweep/SweepFile.cc)
// share: handles closed on scope exit, the library made quiet, and
// attributes. Includes hdf5.h: for those two files only.
#pragma once

#include <hdf5.h>

#include <string>
#include <vector>

#include "engine/io/Hdf5.h"

namespace e2e::hdf5 {

// Closes an HDF5 handle on scope exit.
struct Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  Handle(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// HDF5 prints its own error stack by default; e2esim reports the failure
// itself, once. And HDF5 would close at exit whatever is still open, which
// crashes inside the library for a file whose last write failed (a full
// disk): e2esim closes what it opened itself, so that is turned off (before
// the library's first use).
void Quiet();

// ": <the system's reason>" for a write that just failed — a full disk, a
// file-size limit, a quota, a read-only file system, an I/O error, as errno
// says — or "" when errno names none of them.
std::string SystemReason();

// Closes a file after a write to it failed, without writing anything more
// to it. What HDF5 holds in memory then describes space the file does not
// have (a full disk): closing it normally would write that, and leave a
// file no reader opens ("truncated file"). Its last writes go to /dev/null
// instead, so the file stays as its last flush left it. Never fails.
void CloseWithoutWriting(hid_t file);

// Shuffle and the codec on a dataset's creation properties (chunked
// already); false on failure.
bool SetCompression(hid_t dcpl, Compression c);

// `chunk` values from `values` (`n` of them; the rest of the chunk zeros)
// as HDF5's shuffle and then the codec store a chunk of a dataset of
// SetCompression(c), for H5Dwrite_chunk, from any thread: gzip (deflate,
// level 1: a zlib stream) or lz4 (the LZ4 plugin's format, the chunk one
// block; the only two this packs — PacksChunks). `single`: the dataset is
// float32, each value rounded to nearest as HDF5's conversion does (the
// caller has refused finite values beyond float32's range). Throws RunError.
std::vector<unsigned char> ShuffleAndPack(const double* values, size_t n, size_t chunk, bool single,
                                          Compression c);
inline bool PacksChunks(Compression c) { return c == Compression::kGzip || c == Compression::kLz4; }

// A variable-length UTF-8 string type (the caller closes it).
hid_t TextType();

// Scalar attributes, written anew where they exist; false on failure.
bool WriteTextAttribute(hid_t on, const char* name, const std::string& value);
bool WriteNumberAttribute(hid_t on, const char* name, hid_t type, const void* value);
// "" or −1 where the attribute is not there or cannot be read.
std::string ReadTextAttribute(hid_t on, const char* name);
long ReadLongAttribute(hid_t on, const char* name);

}  // namespace e2e::hdf5
