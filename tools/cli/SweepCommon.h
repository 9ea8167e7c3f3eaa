// What `e2esim sweep` and `e2esim-mpi sweep` share.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "engine/sweep/Sweep.h"
#include "tools/cli/Commands.h"

namespace CLI {
class App;
}

namespace e2e {

// The options of `sweep`, for e2esim and e2esim-mpi.
void AddSweepOptions(CLI::App* cmd, SweepArgs& sweep);

// Runs the members `todo`, handing each result to `done` on the calling
// thread, until done or `stop` says so.
using SweepExecutor = std::function<void(SweepRunner& runner, const std::vector<long>& todo,
                                         const std::function<void(MemberResult&&)>& done,
                                         const std::function<bool()>& stop)>;
// `e2esim sweep` with the members run by `execute`: the definition, the
// output, resuming, progress, the exit status.
int SweepCommandWith(const SweepArgs& args, const SweepExecutor& execute);

// A sweep into a folder (-o FOLDER): each member's run written by the sink
// `run` uses, as FOLDER/member_<m>.csv or, with --format npz, .npz — by the
// process and thread that run it (every rank of e2esim-mpi). Nothing for
// an HDF5 file or a reduction.
void WriteMemberFiles(SweepRunner& runner, const SweepArgs& args);

// The definition the command line gives; throws DiagramError.
SweepDefinition DefinitionOf(const SweepArgs& args);
std::string MemberFailure(const MemberResult& r);

// "e2esim: 120/1000 members, 2 failed, about 3 min 20 s left" on a terminal.
class SweepProgress {
 public:
  SweepProgress(long total, bool show) : total_(total), show_(show) {
    start_ = last_ = std::chrono::steady_clock::now();
  }
  void Done(bool ok);
  void End();

 private:
  long total_, done_ = 0, failed_ = 0;
  bool show_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace e2e
