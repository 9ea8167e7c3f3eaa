// NumPy archives (`.npz`) as e2esim writes them: a ZIP file of `.npy`
// arrays, stored (not compressed), each a one-dimensional array of float64
// (little-endian, '<f8'), as numpy.load reads them. Values are appended one
// array at a time, in any interleaving, each array streamed to a temporary
// file, so that memory stays bounded however long the run; Close writes the
// archive. Members over 4 GiB (5e8 values) and archives over 4 GiB are
// refused with a RunError (ZIP64 is not written).
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace e2e {

bool HasNpzExtension(const std::string& path);

class NpzWriter {
 public:
  // The archive at `path` (written at Close), its arrays named `names`
  // (each a member NAME.npy; names are taken as given).
  NpzWriter(std::string path, std::vector<std::string> names);
  ~NpzWriter();
  NpzWriter(const NpzWriter&) = delete;
  NpzWriter& operator=(const NpzWriter&) = delete;

  void Append(std::size_t array, double value) {
    Array& a = arrays_[array];
    a.pending[a.fill++] = value;
    if (a.fill == kChunk) Spill(a);
  }
  // Writes the archive: every array with all the values appended so far.
  // Throws RunError (naming the file) when it cannot.
  void Close();

 private:
  static constexpr std::size_t kChunk = 8192;
  struct Array {
    std::string name;
    std::FILE* file = nullptr;  // the values spilled so far
    std::size_t count = 0;      // spilled
    std::vector<double> pending = std::vector<double>(kChunk);
    std::size_t fill = 0;
  };
  void Spill(Array& a);

  std::string path_;
  std::vector<Array> arrays_;
  bool closed_ = false;
};

}  // namespace e2e
