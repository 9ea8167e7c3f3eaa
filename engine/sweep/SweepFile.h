// The results of a sweep as one HDF5 file (docs/sweeps.md):
//
//   /                    e2esim, diagram, sweep (the definition as JSON),
//                        members, settings, seeds, reduce, status
//   /settings/<axis>     [S] each setting's value (float64, or strings when
//                        some value is not a number)
//   /members/setting     [M] int64   which setting the member ran
//   /members/seed        [M] uint64  its run seed
//   /members/<axis>      [M] its value of each swept parameter
//   /members/status      [M] int8    0 not run, 1 ok, 2 failed
//   /members/message     [M] string  why it failed ("" if it did not)
//   /members/seconds     [M] float64 its wall time
// and, by --reduce:
//   none    /runs/<m>/<probe>      each member's series, gwpy's TimeSeries
//                                  layout (name, channel, unit, x0, epoch, dx)
//   asd     /asd/<probe>/f         [F] Hz
//           /asd/<probe>/members   [M×F] each member's ASD (NaN if failed)
//           /asd/<probe>/median, p05, p95   [S×F] over each setting's seeds
//   rms     /rms/<probe>           [M]
//   minmax  /min/<probe>, /max/<probe>   [M]
// <m> is the member's number in six or more digits. Every member's result is
// written and flushed as it arrives, so an interrupted sweep leaves a file
// that reads back to its last member, and --resume goes on from it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/Hdf5.h"
#include "engine/io/WriteLock.h"
#include "engine/sweep/Sweep.h"

namespace e2e {

class SweepFile {
 public:
  // Creates `path` (truncated), or with `resume` opens the file a sweep of
  // the same definition left; throws DiagramError if it holds another one
  // (or is not a sweep's file), RunError if it cannot be written.
  // `compression`: the members' series (--reduce none).
  SweepFile(const std::string& path, const SweepDefinition& definition,
            const std::vector<SweepProbe>& probes, bool resume,
            Compression compression = Compression::kGzip);
  ~SweepFile();
  SweepFile(const SweepFile&) = delete;
  SweepFile& operator=(const SweepFile&) = delete;

  // Per member: 0 not run, 1 ok, 2 failed (from the file when resumed).
  const std::vector<std::int8_t>& status() const { return status_; }
  void Write(const MemberResult& r);
  // A member's series compressed as this file stores them (gzip or lz4, every
  // probe's series: --reduce none), into r.packed; from any thread, for
  // SweepRunner::Prepare. Does nothing for other files.
  void Pack(MemberResult& r) const;
  // The summaries over seeds (asd), the root's status; closes the file.
  void Finish(const std::string& status);
  // After a failure: writes the root's status as far as the file can still
  // be written, and closes it; never throws.
  void Abandon(const std::string& status) noexcept;

 private:
  std::int64_t Dataset(const std::string& name);
  void Check(bool ok, const std::string& what) const;
  // Opens the file of this sweep to go on (with file access properties
  // `fapl`), reading which members are done; or creates it, describing the
  // sweep, with its members' tables (false if one could not be made).
  void Reopen(std::int64_t fapl);
  void Create(std::int64_t fapl);
  bool CreateTables();
  // A member's results, by the sweep's reduction: every probe's series
  // (none), its spectra (asd).
  void WriteRun(const MemberResult& r);
  void WriteSpectra(const MemberResult& r);
  std::string path_;
  std::unique_ptr<WriteLock> lock_;  // held while the sweep writes the file
  SweepDefinition definition_;
  std::vector<SweepProbe> probes_;
  std::int64_t file_ = -1;
  std::vector<std::int8_t> status_;
  Compression compression_;
};

// Members in "i:j" (i ≤ m < j, either end may be left out) of a sweep of
// `members`; throws DiagramError at the setting "members".
std::pair<long, long> ParseMemberRange(const std::string& text, long members);

// Merges the files of one sweep run in parts (--members i:j) into `out`:
// each member is taken from the part that ran it. Throws DiagramError if
// the parts hold different sweeps or two of them ran one member, RunError
// for a file that cannot be read or written. Returns the members missing.
long MergeSweepFiles(const std::vector<std::string>& parts, const std::string& out);

}  // namespace e2e
