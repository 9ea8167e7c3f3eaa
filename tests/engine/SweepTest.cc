// Sweeps (engine/sweep/Sweep.h, e2esim sweep and merge): members as the
// runs they stand for, bit for bit whatever the threads, statistics against
// their definitions, failures recorded, interrupted sweeps resumed, parts
// merged, bad input refused.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/analysis/Spectrum.h"
#include "engine/core/Error.h"
#include "engine/io/Csv.h"
#include "engine/io/Hdf5.h"
#include "engine/sweep/Sweep.h"
#include "tests/Harness.h"

namespace e2e::test {
namespace {

// Two noise sources through a filter whose gain is a diagram parameter.
const char* kNoisy = R"x(<diagram name="s" rate="256" duration="8">
  <param name="k" value="1"/>
  <block name="g" type="WhiteNoise"/>
  <block name="h" type="SeismicNoise"><param name="asd" value="0.5:1e-3 20:1e-5"/></block>
  <block name="f" type="Filter"><param name="design" value="zpk([],[2;2],k,&quot;n&quot;)"/></block>
  <block name="sum" type="Sum"/>
  <connect from="g.out" to="f.in"/><connect from="f.out" to="sum.in1"/>
  <connect from="h.out" to="sum.in2"/>
  <probe name="y" signal="sum.out"/><probe name="g" signal="g.out" every="2"/>
</diagram>)x";

std::vector<double> Dataset(const std::string& file, const std::string& name) {
  return ReadHdf5Values(file, name);
}

std::map<std::string, std::vector<double>> RunAs(const std::string& xml, double k,
                                                 std::uint64_t seed) {
  ModelOptions o;
  o.sets["k"] = fmt::format("{}", k);
  o.seed = seed;
  Model m = BuildXml(xml, o);
  return RunProbes(m);
}

TEST(Sweep, AxesParseAsRangesLogRangesAndLists) {
  EXPECT_EQ(ParseSweepAxis("k=0:1:5").values,
            (std::vector<std::string>{"0", "0.25", "0.5", "0.75", "1"}));
  EXPECT_EQ(ParseSweepAxis("a.b=1:100:3:log").values, (std::vector<std::string>{"1", "10", "100"}));
  EXPECT_EQ(ParseSweepAxis("p=SOS,LOS").values, (std::vector<std::string>{"SOS", "LOS"}));
  EXPECT_EQ(ParseSweepAxis("k=2*pi").values, (std::vector<std::string>{"2*pi"}));
  EXPECT_EQ(ParseSweepAxis("k=3:7:1").values, (std::vector<std::string>{"3"}));
  for (const char* bad : {"k", "=1", "k=1:2", "k=a:2:3", "k=1:2:0", "k=1:2:2.5", "k=0:1:3:log",
                          "k=1:2:3:lin", "k=1,,2"})
    EXPECT_THROW(ParseSweepAxis(bad), DiagramError) << bad;
  SweepDefinition d;
  d.axes = {ParseSweepAxis("a=1,2,3"), ParseSweepAxis("b=x,y")};
  d.seeds = 4;
  EXPECT_EQ(d.members(), 24);
  EXPECT_EQ(d.Setting(0), (std::vector<std::string>{"1", "x"}));
  EXPECT_EQ(d.Setting(1), (std::vector<std::string>{"1", "y"}));
  EXPECT_EQ(d.Setting(5), (std::vector<std::string>{"3", "y"}));
  EXPECT_EQ(d.SettingOf(23), 5);
  EXPECT_EQ(d.SeedOf(23), 3u);
}

// Every member's series is the run it stands for (run --seed base+j --set k=…)
// bit for bit, with -j 1 and -j 2 alike, and the file says which member is which.
TEST(Sweep, MembersAreTheirRunsBitForBitWhateverTheThreads) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  const std::string one = dir + "/one.h5", two = dir + "/two.h5";
  auto cmd = [&](const std::string& out, int j) {
    return fmt::format("sweep {} --set k=0.5,2 --seeds 3 --seed 10 -j {} --quiet -o {}", xml, j,
                       out);
  };
  CliResult r = RunCli(cmd(one, 1));
  ASSERT_EQ(r.status, 0) << r.err;
  r = RunCli(cmd(two, 2));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(Dataset(two, "/members/setting"), (std::vector<double>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(Dataset(two, "/members/seed"), (std::vector<double>{10, 11, 12, 10, 11, 12}));
  EXPECT_EQ(Dataset(two, "/members/k"), (std::vector<double>{0.5, 0.5, 0.5, 2, 2, 2}));
  EXPECT_EQ(Dataset(two, "/members/status"), std::vector<double>(6, 1.0));
  double dx = 0;
  for (int m = 0; m < 6; ++m) {
    auto run = RunAs(kNoisy, m < 3 ? 0.5 : 2, 10 + m % 3);
    const std::string base = fmt::format("/runs/{:06d}/", m);
    EXPECT_EQ(ReadHdf5Dataset(two, base + "y", &dx), run["y"]) << m;
    EXPECT_EQ(dx, 1.0 / 256);
    EXPECT_EQ(ReadHdf5Dataset(two, base + "g", &dx), run["g"]) << m;
    EXPECT_EQ(dx, 2.0 / 256);
    EXPECT_EQ(Dataset(one, base + "y"), run["y"]) << m;
  }
  // The realizations of one setting are independent; realization j of two
  // settings is the same noise (the white source, before the gain).
  EXPECT_EQ(Dataset(two, "/runs/000000/g"), Dataset(two, "/runs/000003/g"));
  EXPECT_NE(Dataset(two, "/runs/000000/g"), Dataset(two, "/runs/000001/g"));
}

// --reduce rms, minmax and asd against the members' own series.
TEST(Sweep, ReducedStatisticsAreThoseOfTheMembersSeries) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  for (const char* reduce : {"rms", "minmax", "asd"}) {
    const std::string out = dir + "/" + reduce + ".h5";
    const CliResult r = RunCli(
        fmt::format("sweep {} --set k=1:3:2 --seeds 3 --reduce {} --segment 256 --quiet -o {}", xml,
                    reduce, out));
    ASSERT_EQ(r.status, 0) << r.err;
    std::vector<std::vector<double>> asds;
    for (int m = 0; m < 6; ++m) {
      auto run = RunAs(kNoisy, m < 3 ? 1 : 3, m % 3);
      const auto& y = run["y"];
      if (std::string(reduce) == "rms") {
        double s = 0;
        for (double v : y) s += v * v;
        EXPECT_DOUBLE_EQ(Dataset(out, "/rms/y")[m], std::sqrt(s / y.size()));
      } else if (std::string(reduce) == "minmax") {
        EXPECT_EQ(Dataset(out, "/min/y")[m], *std::min_element(y.begin(), y.end()));
        EXPECT_EQ(Dataset(out, "/max/g")[m], *std::max_element(run["g"].begin(), run["g"].end()));
      } else {
        WelchOptions w;
        w.segment = 256;
        asds.push_back(WelchAsd(y, 256, w).asd);
        // g is recorded every 2 steps: its spectrum on its own grid (128 Hz).
        const Spectrum g = WelchAsd(run["g"], 128, w);
        EXPECT_EQ(Dataset(out, "/asd/g/f"), g.f);
        const auto members = Dataset(out, "/asd/g/members");
        ASSERT_EQ(members.size(), 6 * g.f.size());
        EXPECT_EQ(std::vector<double>(members.begin() + m * g.f.size(),
                                      members.begin() + (m + 1) * g.f.size()),
                  g.asd);
      }
    }
    if (std::string(reduce) != "asd") continue;
    EXPECT_EQ(Dataset(out, "/asd/g/f").back(), 64.0);
    const auto median = Dataset(out, "/asd/y/median"), p95 = Dataset(out, "/asd/y/p95");
    const auto f = Dataset(out, "/asd/y/f");
    ASSERT_EQ(f.size(), 129u);
    ASSERT_EQ(median.size(), 2 * f.size());
    for (size_t j = 0; j < f.size(); ++j)
      for (int s = 0; s < 2; ++s) {
        std::vector<double> v = {asds[3 * s][j], asds[3 * s + 1][j], asds[3 * s + 2][j]};
        std::sort(v.begin(), v.end());
        EXPECT_EQ(median[s * f.size() + j], v[1]);  // of three: the middle one
        EXPECT_DOUBLE_EQ(p95[s * f.size() + j], v[1] + 0.9 * (v[2] - v[1]));
      }
  }
}

// A setting the diagram refuses, and one whose run blows up: their members
// are recorded with the message, the others run, the exit status is 1.
TEST(Sweep, FailingMembersAreRecordedAndTheOthersGoOn) {
  const std::string dir = TempDir(), out = dir + "/f.h5";
  const std::string xml = WriteTemp("f.xml", R"(<diagram name="f" rate="100" duration="20">
    <param name="sigma" value="1"/><param name="a" value="0.5"/>
    <block name="g" type="WhiteNoise"><param name="sigma" value="sigma"/></block>
    <block name="loop" type="Sum"/><block name="d" type="Delay"/><block name="k" type="Gain"><param name="k" value="a"/></block>
    <connect from="g.out" to="loop.in1"/><connect from="loop.out" to="d.in"/>
    <connect from="d.out" to="k.in"/><connect from="k.out" to="loop.in2"/>
    <probe name="y" signal="loop.out"/></diagram>)");
  const CliResult r =
      RunCli("sweep " + xml +
             " --set sigma=1,-1 --set a=0.5,1e30 --seeds 2 --reduce rms --quiet -o " + out);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("members failed"), std::string::npos) << r.err;
  const auto status = Dataset(out, "/members/status");
  // Settings (sigma, a): (1, 0.5) runs; (1, 1e30) overflows; sigma = -1 is refused.
  EXPECT_EQ(status, (std::vector<double>{1, 1, 2, 2, 2, 2, 2, 2}));
  const auto rms = Dataset(out, "/rms/y");
  EXPECT_GT(rms[0], 1.0);
  EXPECT_TRUE(std::isnan(rms[2]));
}

// A sweep run in parts (--members) and resumed, or merged, gives the file
// of the whole sweep run at once; a file of another sweep is refused.
TEST(Sweep, ResumedAndMergedSweepsEqualTheWholeSweep) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  const std::string args = " --set k=1:2:3 --seeds 2 --reduce asd --segment 128 --quiet -o ";
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/whole.h5").status, 0);
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/part.h5 --members 0:2").status, 0);
  EXPECT_EQ(Dataset(dir + "/part.h5", "/members/status"), (std::vector<double>{1, 1, 0, 0, 0, 0}));
  const CliResult resumed = RunCli("sweep " + xml + args + dir + "/part.h5 --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/a.h5 --members 0:3").status, 0);
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/b.h5 --members 3:").status, 0);
  const CliResult merged = RunCli("merge " + dir + "/a.h5 " + dir + "/b.h5 -o " + dir + "/m.h5");
  ASSERT_EQ(merged.status, 0) << merged.err;
  for (const char* name : {"/members/status", "/asd/y/members", "/asd/y/median", "/asd/g/p05"}) {
    const auto whole = Dataset(dir + "/whole.h5", name);
    EXPECT_EQ(Dataset(dir + "/part.h5", name), whole) << name;
    EXPECT_EQ(Dataset(dir + "/m.h5", name), whole) << name;
  }
  // Another definition on resume; two parts that ran one member.
  const CliResult other =
      RunCli("sweep " + xml + " --set k=1:2:4 --seeds 2 --reduce asd --segment 128 --quiet -o " +
             dir + "/part.h5 --resume");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("holds another sweep"), std::string::npos) << other.err;
  // The same command after the diagram was edited (a value, a comment):
  // its files' digest differs, so its members would be another diagram's.
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/edited.h5 --members 0:2").status, 0);
  std::ofstream(xml, std::ios::app) << "<!-- edited -->\n";
  const CliResult edited = RunCli("sweep " + xml + args + dir + "/edited.h5 --resume");
  EXPECT_EQ(edited.status, 2);
  EXPECT_NE(edited.err.find("unedited"), std::string::npos) << edited.err;
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/after.h5 --members 2:").status, 0);
  const CliResult mixed =
      RunCli("merge " + dir + "/edited.h5 " + dir + "/after.h5 -o " + dir + "/mixed.h5");
  EXPECT_EQ(mixed.status, 2) << mixed.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/mixed.h5"));
  const CliResult twice = RunCli("merge " + dir + "/a.h5 " + dir + "/whole.h5 -o " + dir + "/x.h5");
  EXPECT_EQ(twice.status, 2);
  EXPECT_NE(twice.err.find("run by two parts"), std::string::npos) << twice.err;
  // A merge that fails leaves no file, nor a temporary one; an earlier
  // result under that name is as it was.
  EXPECT_FALSE(std::filesystem::exists(dir + "/x.h5"));
  const auto before = Dataset(dir + "/m.h5", "/asd/y/members");
  const CliResult onto_old =
      RunCli("merge " + dir + "/a.h5 " + dir + "/whole.h5 -o " + dir + "/m.h5");
  EXPECT_EQ(onto_old.status, 2);
  EXPECT_EQ(Dataset(dir + "/m.h5", "/asd/y/members"), before);
  for (const auto& e : std::filesystem::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".merging"), std::string::npos) << e.path();
  // Merging onto one of its parts would destroy it: refused, the part kept.
  const auto a = Dataset(dir + "/a.h5", "/members/status");
  const CliResult onto_part = RunCli("merge " + dir + "/a.h5 " + dir + "/b.h5 -o " + dir + "/a.h5");
  EXPECT_EQ(onto_part.status, 2);
  EXPECT_NE(onto_part.err.find("is one of the parts"), std::string::npos) << onto_part.err;
  EXPECT_EQ(Dataset(dir + "/a.h5", "/members/status"), a);
}

// A sweep stopped by SIGINT finishes and writes the members running, exits
// with 128 + SIGINT and says so in the file; one killed outright leaves the
// members written so far. Either, resumed, gives the whole sweep's results.
// While one runs, another sweep or a merge onto its file is refused.
TEST(Sweep, AnInterruptedOrKilledSweepResumesToTheWholeSweep) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  const std::string args =
      " --rate 16384 --duration 8 --set k=1:2:2 --seeds 100 --reduce rms -j 1 --quiet -o ";
  // Reading the file while the sweep writes it (HDF5 locks files by default).
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/whole.h5").status, 0);
  const auto whole = Dataset(dir + "/whole.h5", "/rms/y");
  for (const int signo : {SIGINT, SIGKILL}) {
    const std::string out = dir + (signo == SIGINT ? "/int.h5" : "/kill.h5");
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string cmd = std::string(E2ESIM_EXE) + " sweep " + xml + args + out;
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
      _exit(99);
    }
    // Until some members are written (the status dataset says so).
    for (int i = 0; i < 600; ++i) {
      usleep(20000);
      if (!std::filesystem::exists(out)) continue;
      try {
        const auto st = Dataset(out, "/members/status");
        if (std::count(st.begin(), st.end(), 1.0) >= 5) break;
      } catch (const std::exception&) {  // being written
      }
    }
    if (signo == SIGINT) {
      // While it runs, a second sweep or a merge onto its file is refused
      // (it would truncate or replace the first one's results).
      const CliResult second = RunCli("sweep " + xml + args + out);
      EXPECT_EQ(second.status, 2) << second.err;
      EXPECT_NE(second.err.find("another e2esim is writing this file"), std::string::npos)
          << second.err;
      const CliResult merge = RunCli("merge " + dir + "/whole.h5 -o " + out);
      EXPECT_EQ(merge.status, 2) << merge.err;
      EXPECT_NE(merge.err.find("another e2esim is writing this file"), std::string::npos)
          << merge.err;
    }
    kill(pid, signo);
    int status = 0;
    waitpid(pid, &status, 0);
    if (signo == SIGINT) {
      ASSERT_TRUE(WIFEXITED(status));
      EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
    } else {
      EXPECT_TRUE(WIFSIGNALED(status));
    }
    const auto st = Dataset(out, "/members/status");
    const long done = std::count(st.begin(), st.end(), 1.0);
    EXPECT_GE(done, 5);
    EXPECT_LT(done, 200) << "the sweep ended before the signal";
    const CliResult resumed = RunCli("sweep " + xml + args + out + " --resume");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_EQ(Dataset(out, "/members/status"), std::vector<double>(200, 1.0));
    EXPECT_EQ(Dataset(out, "/rms/y"), whole);
  }
}

// A stop is answered promptly however the sweep spends its time: when its
// writes are slower than its runs (finished members no longer pile up
// unwritten), and when one member runs long (it stops part way and is left
// to --resume, which then gives the uninterrupted sweep's results).
TEST(Sweep, SigintIsAnsweredWithinSecondsWhenWritesLagOrAMemberRunsLong) {
  const std::string dir = TempDir();
  const std::string xml = WriteTemp("w.xml", R"x(<diagram name="w" rate="16384" duration="20">
  <block name="n" type="WhiteNoise"/><block name="g" type="Gain"><param name="k" value="2"/></block>
  <connect from="n.out" to="g.in"/><probe name="a" signal="n.out"/><probe name="b" signal="g.out"/>
</diagram>)x");
  setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  struct Case {
    std::string name, args;
  };
  for (const Case& c : {Case{"writes lag", " --seeds 400 -j 2"},
                        Case{"a long member", " --seeds 2 --duration 3000 --reduce rms -j 2"}}) {
    const std::string out = dir + "/stop.h5";
    std::filesystem::remove(out);
    const pid_t pid = fork();
    if (pid == 0) {
      const std::string cmd =
          std::string(E2ESIM_EXE) + " sweep --quiet " + xml + c.args + " -o " + out;
      execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
      _exit(99);
    }
    for (int i = 0; i < 300 && !std::filesystem::exists(out); ++i) usleep(10000);
    usleep(1500000);  // well into the sweep
    kill(pid, SIGINT);
    int status = 0;
    pid_t ended = 0;
    for (int i = 0; i < 1000 && (ended = waitpid(pid, &status, WNOHANG)) == 0; ++i) usleep(10000);
    if (ended == 0) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      ADD_FAILURE() << c.name << ": still running 10 s after SIGINT";
      continue;
    }
    ASSERT_TRUE(WIFEXITED(status)) << c.name;
    EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT) << c.name;
    EXPECT_NE(ReadHdf5RootText(out, "status").find("interrupted by SIGINT"), std::string::npos)
        << c.name;
  }
  // The long members, resumed, are those of a sweep never interrupted.
  const std::string args = " --seeds 2 --duration 3000 --reduce rms --quiet -o ";
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/stop.h5 --resume").status, 0);
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/whole.h5").status, 0);
  EXPECT_EQ(Dataset(dir + "/stop.h5", "/rms/a"), Dataset(dir + "/whole.h5", "/rms/a"));
}

// A write that fails part way (here a file-size limit; a full disk alike)
// leaves a file every reader opens, holding the members written before it,
// its status saying why it stopped; --resume then completes it to the
// sweep's results. (Closed normally, HDF5 recorded the space the failed
// write wanted, and the file was "truncated" to every reader.)
TEST(Sweep, AFailedWriteLeavesAReadableFileThatResumes) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  const std::string args = " --rate 16384 --duration 4 --seeds 12 -j 2 --quiet -o ";
  ASSERT_EQ(RunCli("sweep " + xml + args + dir + "/whole.h5").status, 0);
  for (const int kib : {600, 1500, 3000, 5000}) {
    const std::string out = dir + fmt::format("/limited{}.h5", kib);
    const std::string cmd = fmt::format("ulimit -f {}; {} sweep {}{}{} 2> {}/err.txt", kib,
                                        E2ESIM_EXE, xml, args, out, dir);
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1) << kib;
    std::ifstream in(dir + "/err.txt");
    const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(err.find("File too large"), std::string::npos) << err;
    const std::string said = ReadHdf5RootText(out, "status");
    EXPECT_EQ(said.rfind("failed: cannot write member", 0), 0u) << said;
    const auto st = Dataset(out, "/members/status");
    const long written = std::count(st.begin(), st.end(), 1.0);
    EXPECT_LT(written, 12) << kib;
    if (kib >= 3000) {
      EXPECT_GT(written, 0) << kib;
    }
    for (long m = 0; m < 12; ++m) {
      if (st[m] != 1.0) continue;
      EXPECT_EQ(Dataset(out, fmt::format("/runs/{:06d}/y", m)),
                Dataset(dir + "/whole.h5", fmt::format("/runs/{:06d}/y", m)))
          << kib << " member " << m;
    }
    const CliResult resumed = RunCli("sweep " + xml + args + out + " --resume");
    ASSERT_EQ(resumed.status, 0) << resumed.err;
    EXPECT_EQ(ReadHdf5RootText(out, "status"), "complete");
    for (long m = 0; m < 12; ++m)
      EXPECT_EQ(Dataset(out, fmt::format("/runs/{:06d}/g", m)),
                Dataset(dir + "/whole.h5", fmt::format("/runs/{:06d}/g", m)))
          << kib << " member " << m;
  }
}

// A setting the diagram refuses is a failed member wherever it falls, the
// first setting too (it refused the whole sweep); a sweep none of whose
// settings builds is refused with the first one's error.
TEST(Sweep, AFirstSettingTheDiagramRefusesIsAFailedMember) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  const CliResult r =
      RunCli("sweep " + xml + " --quiet --set g.sigma=-1,1 --reduce rms -o " + dir + "/f.h5");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("member 0 failed: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sigma is -1, outside its range [0, inf)"), std::string::npos) << r.err;
  EXPECT_EQ(Dataset(dir + "/f.h5", "/members/status"), (std::vector<double>{2, 1}));
  ASSERT_EQ(
      RunCli("sweep " + xml + " --quiet --set g.sigma=1 --reduce rms -o " + dir + "/o.h5").status,
      0);
  EXPECT_EQ(Dataset(dir + "/f.h5", "/rms/y")[1], Dataset(dir + "/o.h5", "/rms/y")[0]);
  const CliResult none =
      RunCli("sweep " + xml + " --quiet --set g.sigma=-1,-2 -o " + dir + "/n.h5");
  EXPECT_EQ(none.status, 2) << none.err;
  EXPECT_NE(none.err.find("sigma is -1, outside its range [0, inf)"), std::string::npos)
      << none.err;
  EXPECT_EQ(std::count(none.err.begin(), none.err.end(), '\n'), 1) << none.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/n.h5"));
}

TEST(Sweep, BadInputIsRefusedWithExitTwo) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"--set k=1:2", "a range is a:b:n"},
           {"--set k=0:1:3:log", "log range"},
           {"--set nope=1,2", "no parameter 'nope'"},
           {"--seeds 0", "seeds"},
           {"--reduce median", "not one of asd, rms, minmax"},
           {"--members 5:2", "holds no member"},
           {"--set k=1,2 --set k=3,4", "given twice"},
           {"--probe nothing.out", "--probe"},
           {"--resume -o " + dir + "/folder", "--resume needs"},
           {"--seeds 1000000000000", "--seeds: 1000000000000 seeds: a sweep has at most 10000000"},
           {"--set k=1:2:100000 --set g.sigma=1:2:1000",
            "--set g.sigma: with it the sweep would have more than 10000000 members"},
           {"--seed 18446744073709551616",
            "--seed: must be a whole number from 0 to "
            "18446744073709551615"},
           {"--seed 18446744073709551615 --seeds 2", "pass 2^64"},
           // A range past the sweep (it was cut to the sweep silently), and
           // spectra every member would fail to take.
           {"--members 0:99999999999", "goes past the last member of this sweep (0:1, 1 members)"},
           {"--members 0:99999999999999999999", "is not a member number"},
           // Series a member could not hold (it was a 10 GB allocation).
           {"--rate 1e9 --duration 1e4", "--reduce none: a member's probes hold"},
           {"--reduce asd --segment 2", "--segment: a segment needs at least 4 samples, not 2"},
           {"--reduce asd --segment 4096",
            "--segment: probe 'y' records 2048 samples, fewer than "
            "a segment of 4096"},
           {"--reduce asd --duration 0.05",
            "--reduce asd: probe 'y' records 13 samples, fewer "
            "than a segment of 16 (give a shorter segment, or a "
            "longer run)"},
       }) {
    const std::string out = args.find(" -o ") == std::string::npos ? " -o " + dir + "/x.h5" : "";
    const CliResult r = RunCli("sweep " + xml + " --quiet " + args + out);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

// A setting that changes what the file holds one of for all members — the
// rate, the duration, a probe's interval — is refused before anything
// runs, naming the setting.
TEST(Sweep, ASettingThatChangesTheResultsShapeIsRefused) {
  const std::string dir = TempDir();
  const std::string xml = WriteTemp("shape.xml", R"(<diagram name="s" rate="fs" duration="len">
  <param name="fs" value="256"/><param name="len" value="1"/><param name="n" value="1"/>
  <block name="g" type="WhiteNoise"/>
  <probe name="y" signal="g.out" every="n"/>
</diagram>)");
  for (const auto& [set, says] : std::vector<std::pair<std::string, std::string>>{
           {"fs=256,512", "e2esim: error: --set fs=512: this setting changes the rate (512 Hz"},
           {"len=1,2", "e2esim: error: --set len=2: this setting changes the number of steps (512"},
           {"n=1,1,4", "e2esim: error: --set n=4: this setting changes how often 'y' is recorded"},
       }) {
    const std::string out = dir + "/shape.h5";
    const CliResult r = RunCli("sweep " + xml + " --quiet --set " + set + " -o " + out);
    EXPECT_EQ(r.status, 2) << set << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << set << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << set;
  }
  // Values that keep the shape run.
  const CliResult ok =
      RunCli("sweep " + xml + " --quiet --set len=1,1 --set n=1,1 -o " + dir + "/same.h5");
  EXPECT_EQ(ok.status, 0) << ok.err;
}

// The CSV folder: members.csv and one file per member, the run's columns.
TEST(Sweep, AFolderOfCsvFilesHoldsTheSameMembers) {
  const std::string dir = TempDir(), xml = WriteTemp("s.xml", kNoisy);
  ASSERT_EQ(RunCli("sweep " + xml + " --set k=2 --seeds 2 --quiet -o " + dir + "/out").status, 0);
  const CsvTable t = ReadCsv(dir + "/out/member_000001.csv", true);
  auto run = RunAs(kNoisy, 2, 1);
  EXPECT_EQ(t.columns[t.Find("y")], run["y"]);
  std::ifstream in(dir + "/out/members.csv");
  const std::string members((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(members.find("member,setting,seed,k,status,seconds,message"), std::string::npos);
  // A smaller sweep into the same folder leaves none of the larger one's
  // members; other files stay.
  std::ofstream(dir + "/out/notes.txt") << "mine";
  std::filesystem::copy_file(dir + "/out/member_000001.csv", dir + "/out/asd_old.csv");
  ASSERT_EQ(RunCli("sweep " + xml + " --set k=2 --seeds 1 --quiet -o " + dir + "/out").status, 0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/member_000000.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/member_000001.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out/asd_old.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/notes.txt"));
  // Probes every 2 and every 3 steps: each sample at its own time, the
  // member's file the run's CSV to the character.
  const std::string two = WriteTemp("two.xml", R"(<diagram name="s" rate="1000" duration="0.05">
  <block name="g" type="Ramp"/>
  <probe name="a" signal="g.out" every="2"/><probe name="b" signal="g.out" every="3"/>
</diagram>)");
  ASSERT_EQ(RunCli("sweep " + two + " --quiet -o " + dir + "/two").status, 0);
  ASSERT_EQ(RunCli("run " + two + " --quiet -o " + dir + "/two.csv").status, 0);
  auto text = [](const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(text(dir + "/two/member_000000.csv"), text(dir + "/two.csv"));
  EXPECT_NE(text(dir + "/two.csv").find("\n0.0030000000000000001,,0.0030000000000000001\n"),
            std::string::npos);
}

}  // namespace
}  // namespace e2e::test
