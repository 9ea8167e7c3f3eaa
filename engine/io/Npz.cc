#include "engine/io/Npz.h"

#include <fmt/format.h>
#include <libdeflate.h>

#include <cerrno>
#include <cstdint>
#include <cstring>

#include "engine/core/Error.h"

namespace e2e {

namespace {

constexpr std::uint64_t kZipLimit = 0xffffffffull;  // without ZIP64

void Put16(std::string& s, std::uint32_t v) {
  s += static_cast<char>(v & 0xff);
  s += static_cast<char>((v >> 8) & 0xff);
}
void Put32(std::string& s, std::uint32_t v) {
  Put16(s, v & 0xffff);
  Put16(s, v >> 16);
}

// The .npy header of a one-dimensional float64 array of `n` values
// (format version 1.0, padded so that the data start on a 64-byte boundary).
std::string NpyHeader(std::size_t n) {
  std::string dict = fmt::format("{{'descr': '<f8', 'fortran_order': False, 'shape': ({},), }}", n);
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict += '\n';
  std::string h = "\x93NUMPY";
  h += '\x01';
  h += '\x00';
  Put16(h, static_cast<std::uint32_t>(dict.size()));
  return h + dict;
}

bool LittleEndian() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

bool HasNpzExtension(const std::string& path) {
  return path.size() > 4 && path.compare(path.size() - 4, 4, ".npz") == 0;
}

NpzWriter::NpzWriter(std::string path, std::vector<std::string> names) : path_(std::move(path)) {
  if (!LittleEndian()) throw RunError("NumPy archives are written on little-endian machines only");
  for (std::string& n : names) {
    Array a;
    a.name = std::move(n);
    a.file = std::tmpfile();
    if (!a.file) throw RunError(path_ + ": cannot make a temporary file: " + std::strerror(errno));
    arrays_.push_back(std::move(a));
  }
}

NpzWriter::~NpzWriter() {
  for (Array& a : arrays_)
    if (a.file) std::fclose(a.file);
}

void NpzWriter::Spill(Array& a) {
  if (a.fill > 0 && std::fwrite(a.pending.data(), sizeof(double), a.fill, a.file) != a.fill)
    throw RunError(path_ + ": cannot write a temporary file: " + std::strerror(errno));
  a.count += a.fill;
  a.fill = 0;
}

namespace {

// The fields a ZIP member's local header and its central directory entry
// share: flags, method (stored), time, date, CRC, sizes, the name's length.
void PutEntry(std::string& s, std::uint32_t crc, std::uint64_t size, std::size_t name) {
  Put16(s, 0);     // flags
  Put16(s, 0);     // stored
  Put16(s, 0);     // time
  Put16(s, 0x21);  // date: 1980-01-01
  Put32(s, crc);
  Put32(s, static_cast<std::uint32_t>(size));
  Put32(s, static_cast<std::uint32_t>(size));
  Put16(s, static_cast<std::uint32_t>(name));
}

std::string LocalHeader(const std::string& member, std::uint32_t crc, std::uint64_t size) {
  std::string local;
  Put32(local, 0x04034b50);  // local file header
  Put16(local, 20);          // version needed: 2.0
  PutEntry(local, crc, size, member.size());
  Put16(local, 0);  // extra
  return local + member;
}

void AddCentralEntry(std::string& central, const std::string& member, std::uint32_t crc,
                     std::uint64_t size, std::uint64_t offset) {
  Put32(central, 0x02014b50);  // central directory entry
  Put16(central, 20);          // made by: 2.0
  Put16(central, 20);          // version needed
  PutEntry(central, crc, size, member.size());
  Put16(central, 0);  // extra
  Put16(central, 0);  // comment
  Put16(central, 0);  // disk
  Put16(central, 0);  // internal attributes
  Put32(central, 0);  // external attributes
  Put32(central, static_cast<std::uint32_t>(offset));
  central += member;
}

std::string EndOfDirectory(std::size_t entries, std::size_t central, std::uint64_t offset) {
  std::string end;
  Put32(end, 0x06054b50);  // end of central directory
  Put16(end, 0);
  Put16(end, 0);
  Put16(end, static_cast<std::uint32_t>(entries));
  Put16(end, static_cast<std::uint32_t>(entries));
  Put32(end, static_cast<std::uint32_t>(central));
  Put32(end, static_cast<std::uint32_t>(offset));
  Put16(end, 0);
  return end;
}

}  // namespace

void NpzWriter::Close() {
  if (closed_) return;
  closed_ = true;
  std::FILE* out = std::fopen(path_.c_str(), "wb");
  if (!out) throw RunError("cannot write '" + path_ + "': " + std::strerror(errno));
  auto fail = [&](const std::string& why) {
    std::fclose(out);
    throw RunError("cannot write '" + path_ + "': " + why);
  };
  auto write = [&](const void* p, std::size_t n) {
    if (n > 0 && std::fwrite(p, 1, n, out) != n) fail(std::strerror(errno));
  };
  std::string central;
  std::uint64_t offset = 0;
  std::vector<char> buffer(std::size_t{1} << 20);
  for (Array& a : arrays_) {
    Spill(a);
    const std::string member = a.name + ".npy";
    const std::string header = NpyHeader(a.count);
    const std::uint64_t size = header.size() + a.count * sizeof(double);
    if (size > kZipLimit || offset > kZipLimit)
      fail(
          fmt::format("'{}' holds {} values, more than an archive without ZIP64 holds (use -o "
                      "NAME.h5)",
                      a.name, a.count));
    // The CRC of the member: the header, then the values as spilled.
    std::uint32_t crc = libdeflate_crc32(0, header.data(), header.size());
    std::rewind(a.file);
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), a.file)) > 0;)
      crc = libdeflate_crc32(crc, buffer.data(), n);
    if (std::ferror(a.file)) fail("cannot read a temporary file back");
    const std::string local = LocalHeader(member, crc, size);
    write(local.data(), local.size());
    write(header.data(), header.size());
    std::rewind(a.file);
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), a.file)) > 0;)
      write(buffer.data(), n);
    AddCentralEntry(central, member, crc, size, offset);
    offset += local.size() + size;
  }
  if (offset + central.size() > kZipLimit) fail("the archive would be over 4 GiB (use -o NAME.h5)");
  const std::string end = EndOfDirectory(arrays_.size(), central.size(), offset);
  write(central.data(), central.size());
  write(end.data(), end.size());
  if (std::fflush(out) != 0) fail(std::strerror(errno));
  if (std::fclose(out) != 0)
    throw RunError("cannot write '" + path_ + "': " + std::strerror(errno));
}

}  // namespace e2e
