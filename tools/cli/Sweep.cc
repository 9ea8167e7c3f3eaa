// e2esim sweep: one diagram over parameter values and seeds, on threads
// (docs/sweeps.md); e2esim merge: the parts of a sweep run in pieces.
#include "engine/sweep/Sweep.h"

#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <thread>

#include "engine/core/Error.h"
#include "engine/io/Csv.h"
#include "engine/io/Hdf5.h"
#include "engine/io/Npz.h"
#include "engine/run/Sinks.h"
#include "engine/sweep/SweepFile.h"
#include "primitives/Registry.h"
#include "tools/cli/Common.h"
#include "tools/cli/Output.h"
#include "tools/cli/SweepCommon.h"

namespace e2e {

namespace {

// A folder of CSV files: members.csv, and by --reduce member_<m>.csv
// (t and the probes, or member_<m>.npz; written by WriteMemberFiles), asd_<probe>.csv (f, then
// median, p05 and p95 of each setting), rms.csv or minmax.csv (a row per member).
class CsvFolder {
 public:
  CsvFolder(const std::string& dir, const SweepDefinition& d, const std::vector<SweepProbe>& probes)
      : dir_(dir), d_(d), probes_(probes), results_(d.members()) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
      throw RunError("cannot create the folder '" + dir + "': " + ec.message());
    // The files of an earlier sweep into this folder go: a member_*.csv of a
    // larger one, or an asd_*.csv of another probe, would read as this one's.
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = e.path().filename().string();
      const bool csv = name.size() > 4 && name.compare(name.size() - 4, 4, ".csv") == 0;
      const bool npz = name.size() > 4 && name.compare(name.size() - 4, 4, ".npz") == 0;
      if (npz && name.rfind("member_", 0) == 0) std::filesystem::remove(e.path(), ec);
      if (csv && (name == "members.csv" || name == "rms.csv" || name == "minmax.csv" ||
                  name.rfind("member_", 0) == 0 || name.rfind("asd_", 0) == 0))
        std::filesystem::remove(e.path(), ec);
    }
  }
  // Each member's run file is written as it runs (WriteMemberFiles); here
  // its row of members.csv and what the reductions keep.
  void Write(MemberResult&& r) { results_[r.member] = std::move(r); }
  void Finish() {
    std::string t = "member,setting,seed";
    for (const auto& a : d_.axes) t += "," + a.name;
    t += ",status,seconds,message\n";
    for (long m = 0; m < d_.members(); ++m) {
      const auto& r = results_[m];
      const bool run = r.has_value();
      t += fmt::format("{},{},{}", m, d_.SettingOf(m), d_.SeedOf(m));
      for (const auto& v : d_.Setting(d_.SettingOf(m))) t += "," + Quote(v);
      t += run ? (r->ok ? ",ok," : ",failed,") : ",not run,";
      if (run) AppendNumber(t, r->seconds);
      t += "," + (run ? Quote(r->message) : std::string()) + "\n";
    }
    Save("members.csv", t);
    if (d_.reduce == Reduce::kRms || d_.reduce == Reduce::kMinMax) {
      const bool rms = d_.reduce == Reduce::kRms;
      std::string s = "member";
      for (const auto& p : probes_)
        s += rms ? "," + p.name : "," + p.name + "_min," + p.name + "_max";
      s += "\n";
      for (long m = 0; m < d_.members(); ++m) {
        s += std::to_string(m);
        for (size_t i = 0; i < probes_.size(); ++i)
          for (size_t j = 0; j < (rms ? 1u : 2u); ++j) {
            s += ',';
            const auto& r = results_[m];
            if (r && r->ok) AppendNumber(s, r->data[i][j]);
          }
        s += "\n";
      }
      Save(rms ? "rms.csv" : "minmax.csv", s);
    }
    if (d_.reduce == Reduce::kAsd) {
      for (size_t i = 0; i < probes_.size(); ++i) {
        std::vector<double> f;  // this probe's grid
        for (const auto& r : results_)
          if (r && r->ok) f = r->frequencies[i];
        std::string s = "f";
        for (long k = 0; k < d_.settings(); ++k)
          s += fmt::format(",s{0}_median,s{0}_p05,s{0}_p95", k);
        s += "\n";
        for (size_t j = 0; j < f.size(); ++j) {
          AppendNumber(s, f[j]);
          for (long k = 0; k < d_.settings(); ++k) {
            std::vector<double> column;
            for (long r = 0; r < d_.seeds; ++r) {
              const auto& res = results_[k * d_.seeds + r];
              if (res && res->ok) column.push_back(res->data[i][j]);
            }
            for (const double q : {0.5, 0.05, 0.95}) {
              s += ',';
              if (!column.empty()) AppendNumber(s, Quantile(column, q));
            }
          }
          s += "\n";
        }
        Save("asd_" + probes_[i].name + ".csv", s);
      }
    }
  }

 private:
  static std::string Quote(const std::string& v) {
    if (v.find_first_of(",\"\n") == std::string::npos) return v;
    std::string q = "\"";
    for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  }
  void Save(const std::string& name, const std::string& text) {
    OutputTarget out(dir_ + "/" + name, OutputTarget::Kind::kStream);
    out.Write(text);
    out.Commit();
  }
  std::string dir_;
  const SweepDefinition& d_;
  std::vector<SweepProbe> probes_;
  std::vector<std::optional<MemberResult>> results_;
};

}  // namespace

// A member's own file: the sink `run` uses for it (engine/run/Sinks.h),
// written to a temporary file and put under its name when the member's
// run completes; a member that fails or is stopped leaves none.
class MemberFile final : public Sink {
 public:
  MemberFile(const Program& program, const std::string& path, bool npz)
      : out_(path, npz ? OutputTarget::Kind::kFile : OutputTarget::Kind::kStream) {
    if (npz)
      sink_ = std::make_unique<NpzSink>(program, out_.temp_path());
    else
      sink_ = std::make_unique<CsvSink>(program, [this](const std::string& t) { out_.Write(t); });
  }
  void Write(const Row& row) override { sink_->Write(row); }
  void Finish(const std::string& status) override {
    sink_->Finish(status);
    out_.Commit();
  }

 private:
  OutputTarget out_;
  std::unique_ptr<Sink> sink_;
};

void WriteMemberFiles(SweepRunner& runner, const SweepArgs& args) {
  if (HasHdf5Extension(args.output) || runner.definition().reduce != Reduce::kNone) return;
  const bool npz = args.format == "npz";
  const std::string dir = args.output;
  runner.WriteMembers([dir, npz](long member, const Program& program) -> std::unique_ptr<Sink> {
    return std::make_unique<MemberFile>(
        program, fmt::format("{}/member_{:06d}.{}", dir, member, npz ? "npz" : "csv"), npz);
  });
}

SweepDefinition DefinitionOf(const SweepArgs& args) {
  SweepDefinition d;
  d.diagram = args.diagram;
  for (const auto& s : args.sets) d.axes.push_back(ParseSweepAxis(s));
  d.seeds = args.seeds;
  d.base_seed = args.seed;
  d.duration = args.duration;
  d.rate = args.rate;
  d.probes = args.probes;
  d.reduce = ParseReduce(args.reduce);
  if (args.segment < 0)
    throw DiagramError(AtSetting("segment"), "give a positive number of samples");
  d.welch.segment = static_cast<size_t>(args.segment);
  d.Check();
  return d;
}

std::string MemberFailure(const MemberResult& r) {
  return fmt::format("e2esim: member {} failed: {}", r.member, r.message);
}

int SweepCommand(const SweepArgs& args) {
  const int threads =
      args.threads > 0 ? args.threads : std::max(1u, std::thread::hardware_concurrency());
  return SweepCommandWith(args, [threads](SweepRunner& runner, const std::vector<long>& todo,
                                          const std::function<void(MemberResult &&)>& done,
                                          const std::function<bool()>& stop) {
    RunMembers(runner, todo, threads, done, stop);
  });
}

namespace {

// The output's options, together: an HDF5 file, or a folder of CSV or NumPy
// member files (a reduction: CSV).
void CheckOutput(const SweepArgs& args, const SweepDefinition& d) {
  if (args.output.empty())
    throw DiagramError({"-o", 0}, "give -o RESULTS.h5 (or a folder for CSV files)");
  const bool hdf5 = HasHdf5Extension(args.output);
  if (HasNpzExtension(args.output))
    throw DiagramError({"-o", 0}, "'" + args.output +
                                      "': a sweep writes RESULTS.h5 or a folder; its members' "
                                      "runs as NumPy archives are -o FOLDER --format npz");
  if (args.format != "csv" && args.format != "npz")
    throw DiagramError(AtSetting("format"), "must be csv or npz, not '" + args.format + "'");
  if (args.format == "npz" && (hdf5 || d.reduce != Reduce::kNone))
    throw DiagramError(AtSetting("format"),
                       hdf5 ? "npz is the format of a folder's member files: give -o FOLDER"
                            : "npz is the format of each member's run (--reduce none); a "
                              "reduction is written as CSV");
  if (args.resume && !hdf5) throw DiagramError(AtSetting("resume"), "--resume needs -o NAME.h5");
}

// What the file says of the sweep as it ends.
std::string FinalStatus(const SweepFile* file, const SweepDefinition& d) {
  long missing = 0, all_failed = 0;
  if (file)
    for (long m = 0; m < d.members(); ++m)
      missing += file->status()[m] == 0, all_failed += file->status()[m] == 2;
  return StopSignal() ? fmt::format("interrupted by {}: {} members not run (--resume goes on)",
                                    SignalName(StopSignal()), missing)
         : missing    ? fmt::format("incomplete: {} of {} members not run", missing, d.members())
         : all_failed ? fmt::format("complete; {} of {} members failed", all_failed, d.members())
                      : std::string("complete");
}

// The exit status, and what the user is told of a stop or failed members.
int Report(const SweepArgs& args, long failed, size_t ran, const std::string& first_failure) {
  const bool hdf5 = HasHdf5Extension(args.output);
  if (StopSignal()) {
    std::cerr << "e2esim: error: stopped by " << SignalName(StopSignal())
              << "; the members run so far are in " << args.output
              << (hdf5 ? " (--resume goes on)" : "") << "\n";
    return 128 + StopSignal();
  }
  if (failed) {
    std::cerr << first_failure << "\n"
              << fmt::format(
                     "e2esim: error: {} of {} members failed; each one's message is in {}\n",
                     failed, ran,
                     hdf5 ? args.output + " (/members/message)" : args.output + "/members.csv");
    return 1;
  }
  return 0;
}

}  // namespace

int SweepCommandWith(const SweepArgs& args, const SweepExecutor& execute) {
  const StopOnSignals stop;
  const SweepDefinition d = DefinitionOf(args);
  CheckOutput(args, d);
  const bool hdf5 = HasHdf5Extension(args.output);
  const Compression compression = CompressionArg(args.compression, hdf5);
  auto [from, to] = args.members.empty() ? std::pair<long, long>{0, d.members()}
                                         : ParseMemberRange(args.members, d.members());
  SweepRunner runner(d, StandardPrimitives());
  std::optional<SweepFile> file;
  std::optional<CsvFolder> folder;
  if (hdf5)
    file.emplace(args.output, runner.definition(), runner.probes(), args.resume, compression);
  if (file)
    runner.Prepare([&f = *file](MemberResult& r) { f.Pack(r); });
  else
    folder.emplace(args.output, runner.definition(), runner.probes());
  WriteMemberFiles(runner, args);
  std::vector<long> todo;
  for (long m = from; m < to; ++m)
    if (!file || file->status()[m] == 0) todo.push_back(m);
  SweepProgress progress(static_cast<long>(todo.size()), !args.quiet && isatty(STDERR_FILENO));
  long failed = 0;
  std::string first_failure;
  auto not_run = [&] {
    long missing = 0;
    if (file)
      for (long m = 0; m < d.members(); ++m) missing += file->status()[m] == 0;
    return missing;
  };
  try {
    execute(
        runner, todo,
        [&](MemberResult&& r) {
          if (!r.ok && failed++ == 0) first_failure = MemberFailure(r);
          progress.Done(r.ok);
          if (file)
            file->Write(r);
          else
            folder->Write(std::move(r));
        },
        [&] { return StopSignal() != 0; });
  } catch (const std::exception& e) {
    // A write that failed, ranks that did not answer: the file says so
    // (as far as it still can be written) rather than "running".
    progress.End();
    if (file)
      file->Abandon(fmt::format("{}: {}; {} members not run (--resume goes on)",
                                StopSignal()
                                    ? std::string("interrupted by ") + SignalName(StopSignal())
                                    : std::string("failed"),
                                e.what(), not_run()));
    throw;
  }
  progress.End();
  if (file) file->Finish(FinalStatus(&*file, d));
  if (folder) folder->Finish();
  return Report(args, failed, todo.size(), first_failure);
}

int MergeCommand(const std::vector<std::string>& parts, const std::string& output) {
  if (output.empty()) throw DiagramError({"-o", 0}, "give -o MERGED.h5");
  const long missing = MergeSweepFiles(parts, output);
  if (missing) {
    std::cerr << fmt::format("e2esim: warning: {} members were run by none of the parts\n",
                             missing);
  }
  return 0;
}

}  // namespace e2e

namespace e2e {

void AddSweepOptions(CLI::App* cmd, SweepArgs& sweep) {
  cmd->add_option("diagram", sweep.diagram, "diagram file")->required();
  cmd->add_option("--set", sweep.sets,
                  "NAME=a:b:n, NAME=a:b:n:log, NAME=v1,v2,... or NAME=v (repeatable: their "
                  "cartesian product)");
  cmd->add_option("--seeds", sweep.seeds, "noise realizations per setting (default 1)");
  cmd->add_option("--seed", sweep.seed, "run seed of the first realization (default 0)")
      ->check(CLI::Validator([](std::string& v) { return SeedProblem(v); }, "0 ≤ N < 2^64"));
  cmd->add_option("-j,--threads", sweep.threads, "threads (default: every core)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("-o,--output", sweep.output, "RESULTS.h5, or a folder for CSV files")->required();
  cmd->add_option("--reduce", sweep.reduce, "none (every member's probes), asd, rms or minmax");
  cmd->add_option("--segment", sweep.segment, "--reduce asd: samples per Welch segment");
  cmd->add_option("--members", sweep.members, "I:J: run members I to J-1 only");
  cmd->add_flag("--resume", sweep.resume,
                "go on with the sweep that RESULTS.h5 holds, skipping finished members");
  cmd->add_option("--duration", sweep.duration, "seconds (overrides the diagram's)");
  cmd->add_option("--rate", sweep.rate, "Hz (overrides the diagram's)");
  cmd->add_option("--probe", sweep.probes, "SIGNAL: also record it (wildcards * ** ?)");
  cmd->add_flag("--quiet", sweep.quiet, "no progress");
  cmd->add_option("--format", sweep.format,
                  "-o FOLDER: each member's run as member_<m>.csv (csv, the default) or .npz");
  cmd->add_option("--compression", sweep.compression,
                  "HDF5 members' series: gzip (the default), lz4, blosc (their readers need "
                  "HDF5's filter plugin) or none");
}

void SweepProgress::Done(bool ok) {
  ++done_;
  failed_ += !ok;
  if (!show_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(250) && done_ < total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double left = elapsed / done_ * (total_ - done_);
  const std::string when =
      left >= 60 ? fmt::format("{:.0f} min {:.0f} s", std::floor(left / 60), std::fmod(left, 60))
                 : fmt::format("{:.0f} s", left);
  std::fprintf(stderr, "\r\033[Ke2esim: %ld/%ld members, %ld failed, about %s left", done_, total_,
               failed_, when.c_str());
}

void SweepProgress::End() {
  if (show_) std::fputs("\r\033[K", stderr);
}

}  // namespace e2e
