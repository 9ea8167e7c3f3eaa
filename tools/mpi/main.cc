// e2esim-mpi: `e2esim sweep` across the ranks of an MPI job (docs/sweeps.md).
//
//   mpirun -n R e2esim-mpi sweep DIAGRAM.xml [the options of e2esim sweep]
//
// Rank 0 owns the output (the same file `e2esim sweep` writes) and hands
// members out one at a time as ranks become free; it also runs members
// itself on a second thread. Every other rank loads the diagram, then
// asks for a member, runs it, sends its result back and asks again. Each
// member's result depends only on the member (engine/sweep/Sweep.h), so the
// file equals the threaded run's bit for bit. One rank per core: a rank
// runs one member at a time (-j is not used).
#include <fmt/format.h>
#include <mpi.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "engine/core/Error.h"
#include "primitives/Registry.h"
#include "tools/cli/Commands.h"
#include "tools/cli/Common.h"
#include "tools/cli/SweepCommon.h"

namespace e2e {
namespace {

constexpr int kResult = 1;  // worker → 0: a result (or nothing yet); asks for the next member
constexpr int kMember = 2;  // 0 → worker: the member to run, −1: no more
constexpr int kStop = 3;    // 0 → worker: the sweep is stopping; stop the member part way

void Put(std::vector<char>& b, const void* p, size_t n) {
  const char* c = static_cast<const char*>(p);
  b.insert(b.end(), c, c + n);
}
template <typename T>
void PutValue(std::vector<char>& b, T v) {
  Put(b, &v, sizeof v);
}
void PutDoubles(std::vector<char>& b, const std::vector<double>& v) {
  PutValue<std::uint64_t>(b, v.size());
  Put(b, v.data(), v.size() * sizeof(double));
}

std::vector<char> Serialize(const MemberResult& r) {
  std::vector<char> b;
  PutValue<std::int64_t>(b, r.member);
  PutValue<char>(b, r.ok);
  PutValue<double>(b, r.seconds);
  PutValue<std::uint64_t>(b, r.message.size());
  Put(b, r.message.data(), r.message.size());
  PutValue<std::uint64_t>(b, r.data.size());
  for (const auto& v : r.data) PutDoubles(b, v);
  PutValue<std::uint64_t>(b, r.frequencies.size());
  for (const auto& f : r.frequencies) PutDoubles(b, f);
  PutValue<char>(b, r.interrupted);
  PutValue<std::int32_t>(b, StopSignal());  // the signal this rank was sent, or 0
  return b;
}

class Reader {
 public:
  explicit Reader(const std::vector<char>& b) : b_(b) {}
  template <typename T>
  T Value() {
    T v;
    Take(&v, sizeof v);
    return v;
  }
  std::vector<double> Doubles() {
    std::vector<double> v(Value<std::uint64_t>());
    Take(v.data(), v.size() * sizeof(double));
    return v;
  }
  std::string Text() {
    std::string s(Value<std::uint64_t>(), '\0');
    Take(s.data(), s.size());
    return s;
  }

 private:
  void Take(void* p, size_t n) {
    if (at_ + n > b_.size()) throw RunError("e2esim-mpi: a truncated message from a rank");
    std::memcpy(p, b_.data() + at_, n);
    at_ += n;
  }
  const std::vector<char>& b_;
  size_t at_ = 0;
};

MemberResult Deserialize(const std::vector<char>& b, int* signo) {
  Reader in(b);
  MemberResult r;
  r.member = in.Value<std::int64_t>();
  r.ok = in.Value<char>();
  r.seconds = in.Value<double>();
  r.message = in.Text();
  r.data.resize(in.Value<std::uint64_t>());
  for (auto& v : r.data) v = in.Doubles();
  r.frequencies.resize(in.Value<std::uint64_t>());
  for (auto& f : r.frequencies) f = in.Doubles();
  r.interrupted = in.Value<char>();
  *signo = in.Value<std::int32_t>();
  return r;
}

// Ranks 1 …: ask, run, answer, until told there is no more. A signal to
// this rank (mpirun passes SIGINT and SIGTERM on as SIGTERM) stops its
// member part way; the answer then says so, and rank 0 stops the sweep.
void Work(SweepRunner& runner) {
  SweepRunner::Worker worker;
  bool told = false;  // rank 0 said stop (another rank was signalled)
  auto hear = [&] {
    int flag = 0;
    MPI_Iprobe(0, kStop, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
    if (flag) {
      MPI_Recv(nullptr, 0, MPI_CHAR, 0, kStop, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      told = true;
    }
    return told;
  };
  // Looked at every 4096 steps of a member (engine/run/Run.h), on this thread.
  worker.stop = [&] { return StopSignal() != 0 || told || hear(); };
  std::vector<char> message;  // the first request carries no result
  for (;;) {
    MPI_Send(message.data(), static_cast<int>(message.size()), MPI_CHAR, 0, kResult,
             MPI_COMM_WORLD);
    std::int64_t member = -1;
    MPI_Recv(&member, 1, MPI_INT64_T, 0, kMember, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (member < 0) {
      hear();  // a stop sent as this rank finished: taken, not left unread
      return;
    }
    MemberResult r = runner.Run(member, worker);
    if (StopSignal()) r.interrupted = true;  // rank 0 is told, whether or not it finished
    message = Serialize(r);
  }
}

// How long rank 0 waits, once the sweep is stopping, for ranks to answer:
// a rank that does not (killed, or stuck) is given up on, the file finished
// with what came back, and the job aborted. Live ranks answer within
// milliseconds (a member's run looks for the stop every 4096 steps); mpirun
// sends SIGKILL 1 s after its SIGTERM (odls_base_sigkill_timeout), and the
// file must say what happened before that.
constexpr auto kStopGrace = std::chrono::milliseconds(300);

// One message, written whole in one write: mpirun forwards a rank's
// output as it reads it, and its own MPI_ABORT banner must not land inside
// the line.
void Say(const std::string& line) {
  const std::string text = line + "\n";
  std::fflush(stderr);
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(STDERR_FILENO, text.data() + done, text.size() - done);
    if (n <= 0) break;
    done += static_cast<size_t>(n);
  }
}

// After rank 0 has read the diagram and opened its output, it says whether
// the sweep goes on (1) or not (0: a mistake it has reported); the others
// wait for that before asking for members.
void Go(int go) { MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD); }

// Rank 0: hands out `todo`, runs members on a thread of its own, and passes
// every result to `done` on this thread.
class Coordinator {
 public:
  Coordinator(SweepRunner& runner, const std::vector<long>& todo, int ranks,
              const std::function<void(MemberResult&&)>& done, const std::function<bool()>& stop)
      : runner_(runner),
        todo_(todo),
        ranks_(ranks),
        workers_(ranks - 1),
        done_(done),
        stop_(stop) {}

  void Run() {
    Go(1);
    own_ = std::thread([this] { RunOwn(); });
    // A result that cannot be written (a full disk) ends the sweep: this
    // rank's own thread is stopped and joined before the failure goes on.
    try {
      while (workers_ > 0 || local_running_) {
        if (stopping_ && std::chrono::steady_clock::now() - *stopping_ > kStopGrace) {
          // Ranks that have not answered: the file keeps what came back.
          if (own_.joinable()) own_.join();
          for (auto& r : local_) done_(std::move(r));
          throw RunError(fmt::format("{} of {} ranks did not answer within {} s of the stop",
                                     workers_, ranks_ - 1, kStopGrace.count() / 1000.0));
        }
        bool idle = !Receive();
        idle &= !PassOwnResults();
        CheckStop();
        if (idle) std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
    } catch (...) {
      halt_ = true;
      if (own_.joinable()) own_.join();
      throw;
    }
    own_.join();
    for (auto& r : local_) done_(std::move(r));
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  long Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (halt_ || next_ >= todo_.size()) return -1;
    return todo_[next_++];
  }

  // This rank's own thread: members until none is left or the sweep stops.
  void RunOwn() {
    SweepRunner::Worker worker;
    worker.stop = [this] { return halt_.load(); };
    try {
      for (long m; (m = Take()) >= 0;) {
        MemberResult r = runner_.Run(m, worker);
        if (r.interrupted) break;
        std::lock_guard<std::mutex> lock(mutex_);
        local_.push_back(std::move(r));
      }
    } catch (...) {
      failure_ = std::current_exception();
    }
    local_running_ = false;
  }

  void CheckStop() {
    if (stop_ && stop_() && !halt_) {
      std::lock_guard<std::mutex> lock(mutex_);
      halt_ = true;
    }
    if (halt_ && !stopping_) {
      stopping_ = std::chrono::steady_clock::now();
      // Every rank stops its member part way and answers within
      // milliseconds; a rank that cannot (killed) is given up on in Run.
      for (int r = 1; r < ranks_; ++r) {
        MPI_Request request;
        MPI_Isend(nullptr, 0, MPI_CHAR, r, kStop, MPI_COMM_WORLD, &request);
        MPI_Request_free(&request);
      }
    }
  }

  // One rank's result, if one has come, and that rank's next member (none:
  // it is done). False if nothing came.
  bool Receive() {
    int flag = 0;
    MPI_Status status;
    if (workers_ > 0) MPI_Iprobe(MPI_ANY_SOURCE, kResult, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return false;
    int size = 0;
    MPI_Get_count(&status, MPI_CHAR, &size);
    buffer_.resize(size);
    MPI_Recv(buffer_.data(), size, MPI_CHAR, status.MPI_SOURCE, kResult, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    if (size > 0) {
      int signo = 0;
      MemberResult r = Deserialize(buffer_, &signo);
      if (signo) RequestStop(signo);  // a rank was signalled: the sweep stops
      if (!r.interrupted) done_(std::move(r));
    }
    CheckStop();
    const std::int64_t member = Take();
    MPI_Send(&member, 1, MPI_INT64_T, status.MPI_SOURCE, kMember, MPI_COMM_WORLD);
    if (member < 0) --workers_;
    return true;
  }

  // The results of this rank's own thread, to `done`. False if none.
  bool PassOwnResults() {
    std::deque<MemberResult> ready;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ready.swap(local_);
    }
    for (auto& r : ready) done_(std::move(r));
    return !ready.empty();
  }

  SweepRunner& runner_;
  const std::vector<long>& todo_;
  const int ranks_;
  int workers_;
  const std::function<void(MemberResult&&)>& done_;
  const std::function<bool()>& stop_;
  std::mutex mutex_;
  size_t next_ = 0;
  std::atomic<bool> halt_{false};
  std::deque<MemberResult> local_;
  std::atomic<bool> local_running_{true};
  std::exception_ptr failure_;
  std::thread own_;
  std::vector<char> buffer_;
  std::optional<std::chrono::steady_clock::time_point> stopping_;
};

void Coordinate(SweepRunner& runner, const std::vector<long>& todo, int ranks,
                const std::function<void(MemberResult&&)>& done,
                const std::function<bool()>& stop) {
  Coordinator(runner, todo, ranks, done, stop).Run();
}

}  // namespace
}  // namespace e2e

int main(int argc, char** argv) {
  using namespace e2e;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  // A write beyond `ulimit -f` fails with EFBIG and is reported, rather than
  // ending the process (as e2esim does).
  std::signal(SIGXFSZ, SIG_IGN);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  CLI::App app{"e2esim-mpi — e2esim sweep across the ranks of an MPI job"};
  app.require_subcommand(1);
  SweepArgs args;
  AddSweepOptions(app.add_subcommand("sweep", "run a diagram over parameter values and seeds"),
                  args);
  int status = 0;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every rank parses the same arguments: rank 0 says what is wrong.
    const int code = rank == 0 ? app.exit(e) : (e.get_exit_code() ? 2 : 0);
    MPI_Finalize();
    return code == 0 ? 0 : 2;
  }
  args.quiet = args.quiet || rank != 0;
  if (rank != 0) {
    const StopOnSignals stop;
    std::unique_ptr<SweepRunner> runner;
    try {
      runner = std::make_unique<SweepRunner>(DefinitionOf(args), StandardPrimitives());
      WriteMemberFiles(*runner, args);  // a folder's member files, written where they run
    } catch (const std::exception&) {   // rank 0 meets the same and reports it
    }
    int go = 0;
    MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (go && !runner) {
      Say(fmt::format("e2esim-mpi: error: rank {} cannot load the diagram rank 0 loaded", rank));
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    try {
      if (go) Work(*runner);
    } catch (const std::exception& e) {
      Say(fmt::format("e2esim-mpi: error: rank {}: {}", rank, e.what()));
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    MPI_Finalize();
    return StopSignal() ? 128 + StopSignal() : 0;
  }
  bool started = false, finished = false;
  try {
    status = SweepCommandWith(args, [&](SweepRunner& runner, const std::vector<long>& todo,
                                        const std::function<void(MemberResult &&)>& done,
                                        const std::function<bool()>& stop) {
      started = true;
      Coordinate(runner, todo, ranks, done, stop);
      finished = true;
    });
  } catch (const DiagramError& e) {
    Say(e.what());
    status = 2;
  } catch (const std::exception& e) {
    if (StopSignal()) {
      Say(
          fmt::format("e2esim-mpi: error: stopped by {}: {}; the members run so far are in {} "
                      "(--resume goes on)",
                      SignalName(StopSignal()), e.what(), args.output));
      status = 128 + StopSignal();
    } else {
      Say(std::string("e2esim-mpi: error: ") + e.what());
      status = 1;
    }
  }
  if (!started) Go(0);                                          // refused before any member ran
  if (started && !finished) MPI_Abort(MPI_COMM_WORLD, status);  // the ranks may be waiting
  MPI_Finalize();
  return status;
}
