#include "engine/sweep/SweepFile.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "engine/core/Error.h"
#include "engine/io/Hdf5Support.h"

namespace e2e {

using hdf5::CloseWithoutWriting;
using hdf5::Handle;
using hdf5::ReadLongAttribute;
using hdf5::ReadTextAttribute;
using hdf5::SetCompression;
using hdf5::TextType;
using hdf5::WriteNumberAttribute;
using hdf5::WriteTextAttribute;

namespace {

hid_t Intermediate() {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  H5Pset_char_encoding(lcpl, H5T_CSET_UTF8);
  return lcpl;
}

// A dataset of `dims` (1-D or 2-D), filled with `fill` where not written.
hid_t CreateDataset(hid_t file, const std::string& name, hid_t type,
                    const std::vector<hsize_t>& dims, const void* fill) {
  const Handle space{H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                     H5Sclose};
  const Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
  if (fill) H5Pset_fill_value(dcpl.id, type, fill);
  H5Pset_fill_time(dcpl.id, H5D_FILL_TIME_ALLOC);
  const Handle lcpl{Intermediate(), H5Pclose};
  return H5Dcreate2(file, name.c_str(), type, space.id, lcpl.id, dcpl.id, H5P_DEFAULT);
}

// Row `row` (of `count` values) of a 1-D ([M], count 1) or 2-D ([M×F]) dataset.
bool WriteRow(hid_t dataset, hid_t type, hsize_t row, hsize_t count, const void* values) {
  const Handle space{H5Dget_space(dataset), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  const hsize_t start[2] = {row, 0}, size[2] = {1, count};
  if (H5Sselect_hyperslab(space.id, H5S_SELECT_SET, start, nullptr, size, nullptr) < 0)
    return false;
  const hsize_t n = count;
  const Handle memory{H5Screate_simple(1, &n, nullptr), H5Sclose};
  (void)rank;
  return H5Dwrite(dataset, type, memory.id, space.id, H5P_DEFAULT, values) >= 0;
}

std::vector<double> ReadDoubles(hid_t file, const std::string& name, std::vector<hsize_t>* dims) {
  const Handle d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) return {};
  const Handle space{H5Dget_space(d.id), H5Sclose};
  hsize_t shape[2] = {0, 1};
  const int rank = H5Sget_simple_extent_dims(space.id, shape, nullptr);
  if (dims) dims->assign(shape, shape + std::max(rank, 1));
  std::vector<double> v(shape[0] * (rank == 2 ? shape[1] : 1));
  if (!v.empty() && H5Dread(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    return {};
  return v;
}

template <typename T>
bool ReadAll(hid_t file, const std::string& name, hid_t type, std::vector<T>* out) {
  const Handle d{H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (d.id < 0) return false;
  const Handle space{H5Dget_space(d.id), H5Sclose};
  out->resize(static_cast<size_t>(H5Sget_simple_extent_npoints(space.id)));
  return out->empty() || H5Dread(d.id, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out->data()) >= 0;
}

bool AllNumbers(const std::vector<std::string>& values, std::vector<double>* numbers) {
  numbers->clear();
  for (const auto& s : values) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size()) return false;
    numbers->push_back(v);
  }
  return true;
}

bool WriteValues(hid_t file, const std::string& name, const std::vector<std::string>& values) {
  std::vector<double> numbers;
  const hsize_t n = values.size();
  if (AllNumbers(values, &numbers)) {
    const Handle d{CreateDataset(file, name, H5T_IEEE_F64LE, {n}, nullptr), H5Dclose};
    return d.id >= 0 &&
           H5Dwrite(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, numbers.data()) >= 0;
  }
  const Handle type{TextType(), H5Tclose};
  const Handle d{CreateDataset(file, name, type.id, {n}, nullptr), H5Dclose};
  std::vector<const char*> texts;
  for (const auto& s : values) texts.push_back(s.c_str());
  return d.id >= 0 && H5Dwrite(d.id, type.id, H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data()) >= 0;
}

std::string RunName(long member) { return fmt::format("/runs/{:06d}", member); }

// The median and 5/95 % points over each setting's members that ran.
bool WriteAsdSummaries(hid_t file, long settings, long seeds,
                       const std::vector<std::int8_t>& status,
                       const std::vector<SweepProbe>& probes) {
  for (const SweepProbe& p : probes) {
    const std::string base = "/asd/" + p.name;
    std::vector<hsize_t> dims;
    const std::vector<double> all = ReadDoubles(file, base + "/members", &dims);
    if (all.empty() || dims.size() != 2) continue;  // no member ran
    const size_t nf = dims[1];
    for (const char* q : {"median", "p05", "p95"})
      if (H5Lexists(file, (base + "/" + q).c_str(), H5P_DEFAULT) > 0)
        H5Ldelete(file, (base + "/" + q).c_str(), H5P_DEFAULT);
    const double nan = NAN;
    const Handle med{
        CreateDataset(file, base + "/median", H5T_IEEE_F64LE, {hsize_t(settings), nf}, &nan),
        H5Dclose};
    const Handle p05{
        CreateDataset(file, base + "/p05", H5T_IEEE_F64LE, {hsize_t(settings), nf}, &nan),
        H5Dclose};
    const Handle p95{
        CreateDataset(file, base + "/p95", H5T_IEEE_F64LE, {hsize_t(settings), nf}, &nan),
        H5Dclose};
    if (med.id < 0 || p05.id < 0 || p95.id < 0) return false;
    std::vector<double> m(nf), lo(nf), hi(nf), column;
    for (long s = 0; s < settings; ++s) {
      for (size_t j = 0; j < nf; ++j) {
        column.clear();
        for (long r = 0; r < seeds; ++r) {
          const long member = s * seeds + r;
          if (status[member] == 1) column.push_back(all[member * nf + j]);
        }
        m[j] = Quantile(column, 0.5);
        lo[j] = Quantile(column, 0.05);
        hi[j] = Quantile(column, 0.95);
      }
      if (!WriteRow(med.id, H5T_NATIVE_DOUBLE, s, nf, m.data()) ||
          !WriteRow(p05.id, H5T_NATIVE_DOUBLE, s, nf, lo.data()) ||
          !WriteRow(p95.id, H5T_NATIVE_DOUBLE, s, nf, hi.data()))
        return false;
    }
  }
  return true;
}

}  // namespace

SweepFile::SweepFile(const std::string& path, const SweepDefinition& d,
                     const std::vector<SweepProbe>& probes, bool resume, Compression compression)
    : path_(path), definition_(d), probes_(probes), compression_(compression) {
  hdf5::Quiet();  // before any other HDF5 call
  RequireCompression(compression);
  status_.assign(d.members(), 0);
  const bool resuming = resume && std::filesystem::exists(path);
  lock_ = std::make_unique<WriteLock>(path, WriteLock::Create::kYes);
  // No raw-data chunk cache: each member's samples reach the file in its
  // H5Dwrite, so a write that fails (a full disk) fails there, before the
  // flush that would record the space it wanted in the superblock
  // (CloseWithoutWriting then leaves the file as the last member left it).
  const Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose};
  H5Pset_cache(fapl.id, 0, 0, 0, 1.0);
  if (resuming)
    Reopen(fapl.id);
  else
    Create(fapl.id);
}

void SweepFile::Reopen(std::int64_t fapl) {
  const SweepDefinition& d = definition_;
  const std::string& path = path_;
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw DiagramError({path, 0}, "not an HDF5 file a sweep wrote: nothing to resume");
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl);
  if (file_ < 0) throw RunError("cannot open '" + path + "' to resume the sweep");
  const std::string was = ReadTextAttribute(file_, "sweep");
  if (was.empty())
    throw DiagramError({path, 0}, "the file is not a sweep's results: nothing to resume");
  if (was != d.Describe())
    throw DiagramError({path, 0}, "the file holds another sweep (" + was +
                                      "), not this one to resume; give the same diagram, "
                                      "unedited (its files' digest is \"sources\"), the same "
                                      "settings, seeds, seed, duration, rate, probes and "
                                      "reduction, or a new file");
  if (!ReadAll(file_, "/members/status", H5T_NATIVE_INT8, &status_) ||
      status_.size() != static_cast<size_t>(d.members()))
    throw RunError("cannot read the members' status from '" + path + "'");
}

void SweepFile::Create(std::int64_t fapl) {
  const SweepDefinition& d = definition_;
  const std::string& path = path_;
  const long members = d.members(), settings = d.settings();
  file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  if (file_ < 0) throw RunError("cannot create the HDF5 file '" + path + "'");
  const std::int64_t m64 = members, s64 = settings, seeds = d.seeds;
  const std::uint64_t base = d.base_seed;
  Check(WriteTextAttribute(file_, "e2esim", E2ESIM_VERSION) &&
            WriteTextAttribute(file_, "diagram", d.diagram) &&
            WriteTextAttribute(file_, "sweep", d.Describe()) &&
            WriteTextAttribute(file_, "reduce", ReduceName(d.reduce)) &&
            WriteNumberAttribute(file_, "members", H5T_NATIVE_INT64, &m64) &&
            WriteNumberAttribute(file_, "settings", H5T_NATIVE_INT64, &s64) &&
            WriteNumberAttribute(file_, "seeds", H5T_NATIVE_INT64, &seeds) &&
            WriteNumberAttribute(file_, "base_seed", H5T_NATIVE_UINT64, &base) &&
            WriteTextAttribute(file_, "status", "running"),
        "the description of the sweep");
  Check(CreateTables(), "the members' tables");
  Check(H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0, "the file");
}

bool SweepFile::CreateTables() {
  const SweepDefinition& d = definition_;
  const long members = d.members(), settings = d.settings();
  std::vector<std::int64_t> setting(members);
  std::vector<std::uint64_t> seed(members);
  for (long m = 0; m < members; ++m) setting[m] = d.SettingOf(m), seed[m] = d.SeedOf(m);
  const hsize_t n = members;
  const std::int8_t zero = 0;
  const double nan = NAN;
  bool ok = true;
  {
    const Handle ds{CreateDataset(file_, "/members/setting", H5T_STD_I64LE, {n}, nullptr),
                    H5Dclose};
    ok = ok && ds.id >= 0 &&
         H5Dwrite(ds.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, setting.data()) >= 0;
    const Handle dd{CreateDataset(file_, "/members/seed", H5T_STD_U64LE, {n}, nullptr), H5Dclose};
    ok = ok && dd.id >= 0 &&
         H5Dwrite(dd.id, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, seed.data()) >= 0;
    const Handle st{CreateDataset(file_, "/members/status", H5T_STD_I8LE, {n}, &zero), H5Dclose};
    const Handle type{TextType(), H5Tclose};
    const Handle msg{CreateDataset(file_, "/members/message", type.id, {n}, nullptr), H5Dclose};
    const Handle sec{CreateDataset(file_, "/members/seconds", H5T_IEEE_F64LE, {n}, &nan), H5Dclose};
    ok = ok && st.id >= 0 && msg.id >= 0 && sec.id >= 0;
  }
  for (size_t a = 0; a < d.axes.size(); ++a) {
    std::vector<std::string> per_setting, per_member;
    for (long s = 0; s < settings; ++s) per_setting.push_back(d.Setting(s)[a]);
    for (long m = 0; m < members; ++m) per_member.push_back(per_setting[d.SettingOf(m)]);
    ok = ok && WriteValues(file_, "/settings/" + d.axes[a].name, per_setting) &&
         WriteValues(file_, "/members/" + d.axes[a].name, per_member);
  }
  for (const SweepProbe& p : probes_) {
    if (d.reduce == Reduce::kRms) {
      const Handle r{CreateDataset(file_, "/rms/" + p.name, H5T_IEEE_F64LE, {n}, &nan), H5Dclose};
      ok = ok && r.id >= 0;
    } else if (d.reduce == Reduce::kMinMax) {
      const Handle lo{CreateDataset(file_, "/min/" + p.name, H5T_IEEE_F64LE, {n}, &nan), H5Dclose};
      const Handle hi{CreateDataset(file_, "/max/" + p.name, H5T_IEEE_F64LE, {n}, &nan), H5Dclose};
      ok = ok && lo.id >= 0 && hi.id >= 0;
    }
  }
  return ok;
}

SweepFile::~SweepFile() {
  // Not finished: a failure is on its way out; the file stays as its last
  // flush left it.
  if (file_ >= 0) CloseWithoutWriting(file_);
}

void SweepFile::Check(bool ok, const std::string& what) const {
  if (!ok) throw RunError("cannot write " + what + " to '" + path_ + "'" + hdf5::SystemReason());
}

std::int64_t SweepFile::Dataset(const std::string& name) {
  const hid_t d = H5Dopen2(file_, name.c_str(), H5P_DEFAULT);
  Check(d >= 0, name);
  return d;
}

// The chunk of a member's series of n values: n when shorter than 16384.
static hsize_t ChunkOf(hsize_t n) { return std::min<hsize_t>(std::max<hsize_t>(n, 1), 16384); }

void SweepFile::Pack(MemberResult& r) const {
  if (!hdf5::PacksChunks(compression_) || definition_.reduce != Reduce::kNone || !r.ok) return;
  r.packed.assign(r.data.size(), {});
  for (size_t i = 0; i < r.data.size(); ++i) {
    const std::vector<double>& x = r.data[i];
    const size_t chunk = ChunkOf(x.size());
    for (size_t at = 0; at < x.size(); at += chunk)
      r.packed[i].push_back(hdf5::ShuffleAndPack(x.data() + at, std::min(chunk, x.size() - at),
                                                 chunk, false, compression_));
  }
}

void SweepFile::WriteRun(const MemberResult& r) {
  const std::string what = fmt::format("member {}", r.member);
  const std::string group = RunName(r.member);
  if (H5Lexists(file_, "/runs", H5P_DEFAULT) > 0 &&
      H5Lexists(file_, group.c_str(), H5P_DEFAULT) > 0)
    H5Ldelete(file_, group.c_str(), H5P_DEFAULT);  // left by an interrupted sweep
  for (size_t i = 0; i < probes_.size(); ++i) {
    const SweepProbe& p = probes_[i];
    const std::vector<double>& x = r.data[i];
    const hsize_t n = x.size(), chunk = ChunkOf(n);
    const Handle space{H5Screate_simple(1, &n, nullptr), H5Sclose};
    const Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
    bool ok = H5Pset_chunk(dcpl.id, 1, &chunk) >= 0 && SetCompression(dcpl.id, compression_);
    const Handle lcpl{Intermediate(), H5Pclose};
    const Handle d{H5Dcreate2(file_, (group + "/" + p.name).c_str(), H5T_IEEE_F64LE, space.id,
                              lcpl.id, dcpl.id, H5P_DEFAULT),
                   H5Dclose};
    const double x0 = 0;
    // Compressed already, on the thread that ran the member (Pack): its
    // chunks as HDF5's filters would have stored them.
    const bool packed = r.packed.size() == probes_.size();
    bool written = d.id >= 0 && n == 0;
    if (d.id >= 0 && n > 0 && packed) {
      written = true;
      for (size_t c = 0; c < r.packed[i].size() && written; ++c) {
        const hsize_t offset = c * chunk;
        written = H5Dwrite_chunk(d.id, H5P_DEFAULT, 0, &offset, r.packed[i][c].size(),
                                 r.packed[i][c].data()) >= 0;
      }
    } else if (d.id >= 0 && n > 0) {
      written = H5Dwrite(d.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, x.data()) >= 0;
    }
    ok = ok && written && WriteTextAttribute(d.id, "name", p.name) &&
         WriteTextAttribute(d.id, "channel", p.channel) &&
         WriteTextAttribute(d.id, "unit", p.unit) &&
         WriteNumberAttribute(d.id, "x0", H5T_NATIVE_DOUBLE, &x0) &&
         WriteNumberAttribute(d.id, "epoch", H5T_NATIVE_DOUBLE, &x0) &&
         WriteNumberAttribute(d.id, "dx", H5T_NATIVE_DOUBLE, &p.dx);
    Check(ok, what + "'s probe " + p.name);
  }
}

void SweepFile::WriteSpectra(const MemberResult& r) {
  const hsize_t m = r.member;
  const std::string what = fmt::format("member {}", r.member);
  for (size_t i = 0; i < probes_.size(); ++i) {
    const std::string base = "/asd/" + probes_[i].name;
    const hsize_t nf = r.data[i].size();
    if (H5Lexists(file_, "/asd", H5P_DEFAULT) <= 0 ||
        H5Lexists(file_, base.c_str(), H5P_DEFAULT) <= 0) {
      const double nan = NAN;
      const Handle rows{CreateDataset(file_, base + "/members", H5T_IEEE_F64LE,
                                      {hsize_t(definition_.members()), nf}, &nan),
                        H5Dclose};
      const Handle f{CreateDataset(file_, base + "/f", H5T_IEEE_F64LE, {nf}, nullptr), H5Dclose};
      Check(rows.id >= 0 && f.id >= 0 &&
                H5Dwrite(f.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT,
                         r.frequencies[i].data()) >= 0,
            base);
    }
    const Handle rows{Dataset(base + "/members"), H5Dclose};
    Check(WriteRow(rows.id, H5T_NATIVE_DOUBLE, m, nf, r.data[i].data()), what);
  }
}

void SweepFile::Write(const MemberResult& r) {
  const hsize_t m = r.member;
  const std::string what = fmt::format("member {}", r.member);
  if (r.ok) {
    switch (definition_.reduce) {
      case Reduce::kNone:
        WriteRun(r);
        break;
      case Reduce::kAsd:
        WriteSpectra(r);
        break;
      case Reduce::kRms:
        for (size_t i = 0; i < probes_.size(); ++i) {
          const Handle d{Dataset("/rms/" + probes_[i].name), H5Dclose};
          Check(WriteRow(d.id, H5T_NATIVE_DOUBLE, m, 1, r.data[i].data()), what);
        }
        break;
      case Reduce::kMinMax:
        for (size_t i = 0; i < probes_.size(); ++i) {
          const Handle lo{Dataset("/min/" + probes_[i].name), H5Dclose};
          const Handle hi{Dataset("/max/" + probes_[i].name), H5Dclose};
          Check(WriteRow(lo.id, H5T_NATIVE_DOUBLE, m, 1, &r.data[i][0]) &&
                    WriteRow(hi.id, H5T_NATIVE_DOUBLE, m, 1, &r.data[i][1]),
                what);
        }
        break;
    }
  }
  // The status last: a member is done once its status says so.
  const Handle sec{Dataset("/members/seconds"), H5Dclose};
  const Handle msg{Dataset("/members/message"), H5Dclose};
  const Handle st{Dataset("/members/status"), H5Dclose};
  const Handle type{TextType(), H5Tclose};
  const char* text = r.message.c_str();
  const std::int8_t status = r.ok ? 1 : 2;
  Check(WriteRow(sec.id, H5T_NATIVE_DOUBLE, m, 1, &r.seconds) &&
            WriteRow(msg.id, type.id, m, 1, &text) &&
            WriteRow(st.id, H5T_NATIVE_INT8, m, 1, &status),
        what);
  Check(H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0, what);
  status_[r.member] = status;
}

void SweepFile::Abandon(const std::string& status) noexcept {
  if (file_ < 0) return;
  // As the last flush left it (every member's write ends with one), then
  // opened again to be told the status, if that can still be written.
  CloseWithoutWriting(file_);
  file_ = -1;
  const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return;
  if (WriteTextAttribute(f, "status", status) && H5Fflush(f, H5F_SCOPE_GLOBAL) >= 0)
    H5Fclose(f);
  else
    CloseWithoutWriting(f);
}

void SweepFile::Finish(const std::string& status) {
  if (definition_.reduce == Reduce::kAsd)
    Check(WriteAsdSummaries(file_, definition_.settings(), definition_.seeds, status_, probes_),
          "the ASDs' percentiles");
  Check(WriteTextAttribute(file_, "status", status), "the status");
  const herr_t closed = H5Fclose(file_);
  file_ = -1;
  Check(closed >= 0, "the file");
}

std::pair<long, long> ParseMemberRange(const std::string& text, long members) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw DiagramError(AtSetting("members"),
                       "give a range i:j of member numbers, not '" + text + "'");
  auto read = [&](const std::string& s, long fallback) {
    if (s.empty()) return fallback;
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (end != s.c_str() + s.size() || v < 0 || errno == ERANGE)
      throw DiagramError(AtSetting("members"), "'" + s + "' is not a member number (0 up)");
    return v;
  };
  const long from = read(text.substr(0, colon), 0);
  const long to = read(text.substr(colon + 1), members);
  if (from >= to || to > members)
    throw DiagramError(AtSetting("members"),
                       fmt::format("{} {} of this sweep (0:{}, {} members)", text,
                                   from >= to ? "holds no member" : "goes past the last member",
                                   members, members));
  return {from, to};
}

namespace {

// The sweep definition the parts share (an error if one holds another).
std::string CommonDefinition(const std::vector<std::string>& parts) {
  std::string definition;
  for (const auto& p : parts) {
    if (H5Fis_hdf5(p.c_str()) <= 0) throw DiagramError({p, 0}, "not an HDF5 file a sweep wrote");
    const Handle f{H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    const std::string d = f.id >= 0 ? ReadTextAttribute(f.id, "sweep") : "";
    if (d.empty()) throw DiagramError({p, 0}, "not a sweep's results");
    if (definition.empty()) definition = d;
    if (d != definition)
      throw DiagramError({p, 0}, "holds another sweep than " + parts[0] + " (" + d + ")");
  }
  return definition;
}

// The probes' datasets of a part (the kind of its sweep).
std::vector<std::string> ProbeTables(hid_t part) {
  std::vector<std::string> tables;
  for (const char* group : {"/rms", "/min", "/max", "/asd"}) {
    if (H5Lexists(part, group, H5P_DEFAULT) <= 0) continue;
    const Handle g{H5Gopen2(part, group, H5P_DEFAULT), H5Gclose};
    hsize_t count = 0;
    H5Gget_num_objs(g.id, &count);
    for (hsize_t i = 0; i < count; ++i) {
      char name[1024];
      H5Gget_objname_by_idx(g.id, i, name, sizeof name);
      tables.push_back(std::string(group) + "/" + name + (group[1] == 'a' ? "/members" : ""));
    }
  }
  return tables;
}

// Member m of `part` copied into `file`: its run or its rows, its seconds,
// message and status; false on a failed write.
bool MergeMember(hid_t file, hid_t part, long m, const std::string& reduce,
                 const std::vector<std::string>& tables, const std::vector<std::int8_t>& theirs,
                 const std::vector<double>& seconds, const std::vector<char*>& messages,
                 hid_t text) {
  bool ok = true;
  if (reduce == "none") {
    const std::string run = RunName(m);
    if (H5Lexists(file, "/runs", H5P_DEFAULT) <= 0) {
      const Handle g{H5Gcreate2(file, "/runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose};
    }
    if (theirs[m] == 1)
      ok = H5Ocopy(part, run.c_str(), file, run.c_str(), H5P_DEFAULT, H5P_DEFAULT) >= 0;
  }
  for (const std::string& t : tables) {
    if (theirs[m] != 1) break;
    std::vector<hsize_t> dims;
    const std::vector<double> all = ReadDoubles(part, t, &dims);
    const size_t width = dims.size() == 2 ? dims[1] : 1;
    if (H5Lexists(file, t.c_str(), H5P_DEFAULT) <= 0) {  // the first part ran none
      const double nan = NAN;
      std::vector<hsize_t> shape = dims;
      const Handle d{CreateDataset(file, t, H5T_IEEE_F64LE, shape, &nan), H5Dclose};
      ok = ok && d.id >= 0;
      if (t.rfind("/asd/", 0) == 0) {
        const std::string f = t.substr(0, t.size() - 8) + "/f";
        if (H5Lexists(file, f.c_str(), H5P_DEFAULT) <= 0)
          ok = ok && H5Ocopy(part, f.c_str(), file, f.c_str(), H5P_DEFAULT, H5P_DEFAULT) >= 0;
      }
    }
    const Handle d{H5Dopen2(file, t.c_str(), H5P_DEFAULT), H5Dclose};
    ok = ok && d.id >= 0 && all.size() >= (m + 1) * width &&
         WriteRow(d.id, H5T_NATIVE_DOUBLE, m, width, &all[m * width]);
  }
  const Handle st{H5Dopen2(file, "/members/status", H5P_DEFAULT), H5Dclose};
  const Handle sec{H5Dopen2(file, "/members/seconds", H5P_DEFAULT), H5Dclose};
  const Handle msg{H5Dopen2(file, "/members/message", H5P_DEFAULT), H5Dclose};
  ok = ok && WriteRow(sec.id, H5T_NATIVE_DOUBLE, m, 1, &seconds[m]) &&
       WriteRow(msg.id, text, m, 1, &messages[m]) &&
       WriteRow(st.id, H5T_NATIVE_INT8, m, 1, &theirs[m]);
  return ok;
}

// The ASDs' percentiles over the seeds, recomputed from every member merged.
bool RefreshSpectra(hid_t file, long settings, long seeds, const std::vector<std::int8_t>& status) {
  std::vector<SweepProbe> probes;
  if (H5Lexists(file, "/asd", H5P_DEFAULT) > 0) {
    const Handle g{H5Gopen2(file, "/asd", H5P_DEFAULT), H5Gclose};
    hsize_t count = 0;
    H5Gget_num_objs(g.id, &count);
    for (hsize_t i = 0; i < count; ++i) {
      char name[1024];
      H5Gget_objname_by_idx(g.id, i, name, sizeof name);
      probes.push_back({name, "", "", 0});
    }
  }
  return WriteAsdSummaries(file, settings, seeds, status, probes);
}

}  // namespace

namespace {

// The parts merged into `out`, a copy of the first part, messages naming
// `named` (the file the user asked for); returns the members none ran.
long MergeInto(const std::vector<std::string>& parts, const std::string& out,
               const std::string& named) {
  std::error_code ec;
  std::filesystem::copy_file(parts[0], out, std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw RunError("cannot write '" + named + "': " + ec.message());
  const Handle file{H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose};
  if (file.id < 0) throw RunError("cannot open '" + named + "' to merge into it");
  const long members = ReadLongAttribute(file.id, "members");
  const long settings = ReadLongAttribute(file.id, "settings");
  const long seeds = ReadLongAttribute(file.id, "seeds");
  const std::string reduce = ReadTextAttribute(file.id, "reduce");
  std::vector<std::int8_t> status;
  if (members < 0 || !ReadAll(file.id, "/members/status", H5T_NATIVE_INT8, &status))
    throw RunError("cannot read the members of '" + parts[0] + "'");
  const Handle text{TextType(), H5Tclose};
  for (size_t k = 1; k < parts.size(); ++k) {
    const Handle part{H5Fopen(parts[k].c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    std::vector<std::int8_t> theirs;
    std::vector<double> seconds;
    std::vector<char*> messages;
    struct FreeStrings {  // the strings HDF5 allocated, however the merge ends
      std::vector<char*>& s;
      ~FreeStrings() {
        for (char* m : s) H5free_memory(m);
      }
    } free_strings{messages};
    if (!ReadAll(part.id, "/members/status", H5T_NATIVE_INT8, &theirs) ||
        !ReadAll(part.id, "/members/seconds", H5T_NATIVE_DOUBLE, &seconds) ||
        !ReadAll(part.id, "/members/message", text.id, &messages))
      throw RunError("cannot read the members of '" + parts[k] + "'");
    const std::vector<std::string> tables = ProbeTables(part.id);
    for (long m = 0; m < members; ++m) {
      if (theirs[m] == 0) continue;
      if (status[m] != 0)
        throw DiagramError({parts[k], 0}, fmt::format("member {} was run by two parts", m));
      if (!MergeMember(file.id, part.id, m, reduce, tables, theirs, seconds, messages, text.id))
        throw RunError(fmt::format("cannot merge member {} of '{}' into '{}'", m, parts[k], named));
      status[m] = theirs[m];
    }
  }
  long missing = 0, failed = 0;
  for (const auto s : status) missing += s == 0, failed += s == 2;
  if (reduce == "asd" && !RefreshSpectra(file.id, settings, seeds, status))
    throw RunError("cannot write the ASDs' percentiles to '" + named + "'");
  const std::string s = missing
                            ? fmt::format("incomplete: {} of {} members not run", missing, members)
                        : failed ? fmt::format("complete; {} of {} members failed", failed, members)
                                 : std::string("complete");
  if (!WriteTextAttribute(file.id, "status", s)) throw RunError("cannot write '" + named + "'");
  return missing;
}

}  // namespace

long MergeSweepFiles(const std::vector<std::string>& parts, const std::string& out) {
  hdf5::Quiet();  // before any other HDF5 call
  if (parts.empty()) throw DiagramError({}, "merge: give the parts' files");
  for (const std::string& p : parts) {
    std::error_code ec;
    if (std::filesystem::equivalent(p, out, ec))
      throw DiagramError({"-o", 0}, "'" + out + "' is one of the parts; merge into another file");
  }
  CommonDefinition(parts);
  const WriteLock lock(out, WriteLock::Create::kNo);  // not while a sweep writes it
  // Merged beside the output and renamed onto it at the end: a merge that
  // fails leaves no file that looks like a result (and an old one as it was).
  const std::filesystem::path target(out);
  const std::filesystem::path temp =
      target.parent_path() / ("." + target.filename().string() + ".merging");
  long missing = 0;
  try {
    missing = MergeInto(parts, temp.string(), out);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(temp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    throw RunError("cannot write '" + out + "': " + ec.message());
  }
  return missing;
}

}  // namespace e2e
