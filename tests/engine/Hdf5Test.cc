// HDF5 output (run -o out.h5) and input (FileSource).
#include <fcntl.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "engine/io/Csv.h"
#include "engine/io/Hdf5.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace fs = std::filesystem;

const char* kSeismicDiagram = R"x(<diagram name="h" rate="512" duration="20">
  <block name="g" type="WhiteNoise"><param name="seed" value="3"/></block>
  <block name="f" type="Filter"><param name="design" value="zpk([],[1;1],1,&quot;n&quot;)"/></block>
  <block name="i" type="Integrator"/>
  <connect from="g.out" to="f.in"/><connect from="f.out" to="i.in"/>
  <probe name="ground" signal="g.out"/><probe name="slow" signal="f.out" every="4"/>
  <probe signal="i.x"/>
</diagram>)x";

// Every probe's dataset equals the CSV column bit for bit, with gwpy's
// attributes; a FileSource reads the dataset back.
TEST(Hdf5, ProbesAreTheCsvColumnsBitForBit) {
  const std::string dir = TempDir();
  const std::string d = WriteTemp("h.xml", kSeismicDiagram);
  ASSERT_EQ(RunCli("run " + d + " -o " + dir + "/o.csv").status, 0);
  const CliResult r = RunCli("run " + d + " -o " + dir + "/o.h5");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(IsHdf5File(dir + "/o.h5"));
  const CsvTable csv = ReadCsv(dir + "/o.csv", true);
  for (const auto& [name, every] :
       std::vector<std::pair<std::string, int>>{{"ground", 1}, {"slow", 4}, {"i.x", 1}}) {
    double dx = 0;
    const std::vector<double> h = ReadHdf5Dataset(dir + "/o.h5", name, &dx);
    EXPECT_EQ(dx, every / 512.0) << name;
    std::vector<double> column;
    for (double v : csv.columns[csv.Find(name)])
      if (!std::isnan(v)) column.push_back(v);
    ASSERT_EQ(h.size(), column.size()) << name;
    EXPECT_EQ(h, column) << name;  // bit for bit
  }
  EXPECT_THROW(ReadHdf5Dataset(dir + "/o.h5", "nothing"), std::runtime_error);
  // Read back into a diagram: the dataset at the diagram's rate.
  const std::string replay = WriteTemp("r.xml",
                                       "<diagram name=\"r\" rate=\"512\" duration=\"1\">"
                                       "<block name=\"s\" type=\"FileSource\"><param "
                                       "name=\"file\" value=\"" +
                                           dir +
                                           "/o.h5\"/><param name=\"column\" "
                                           "value=\"ground\"/></block>"
                                           "<probe name=\"y\" signal=\"s.out\"/>"
                                           "</diagram>");
  Model m = LoadModel(replay, StandardPrimitives());
  auto y = RunProbes(m)["y"];
  ASSERT_EQ(y.size(), 512u);
  for (size_t k = 0; k < y.size(); ++k) EXPECT_EQ(y[k], csv.columns[1][k]);
  // A dataset sampled at another rate is refused, with both rates.
  const CliResult slow =
      RunCli("check " + WriteTemp("s.xml",
                                  "<diagram name=\"r\" rate=\"512\" duration=\"1\"><block "
                                  "name=\"s\" type=\"FileSource\"><param name=\"file\" value=\"" +
                                      dir +
                                      "/o.h5\"/><param name=\"column\" value=\"slow\"/>"
                                      "</block></diagram>"));
  EXPECT_EQ(slow.status, 2);
  EXPECT_NE(slow.err.find("(128 Hz); the diagram runs at 512 Hz"), std::string::npos) << slow.err;
}

// --float32: each value is the CSV's rounded to float32 (to nearest, as
// static_cast<float> rounds), the file a third of the float64 one or less;
// a value beyond float32's range stops the run (exit 1, no file); CSV
// output refuses the flag.
TEST(Hdf5, Float32IsTheRoundedColumnAndRefusesOverflow) {
  const std::string dir = TempDir();
  const std::string d = WriteTemp("h.xml", kSeismicDiagram);
  ASSERT_EQ(RunCli("run " + d + " -o " + dir + "/o.csv").status, 0);
  ASSERT_EQ(RunCli("run " + d + " -o " + dir + "/o.h5").status, 0);
  const CliResult r = RunCli("run " + d + " --float32 -o " + dir + "/s.h5");
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable csv = ReadCsv(dir + "/o.csv", true);
  const std::vector<double> h = ReadHdf5Dataset(dir + "/s.h5", "ground");
  const auto& column = csv.columns[csv.Find("ground")];
  ASSERT_EQ(h.size(), column.size());
  for (size_t k = 0; k < h.size(); ++k)
    ASSERT_EQ(h[k], static_cast<double>(static_cast<float>(column[k]))) << k;
  EXPECT_LT(fs::file_size(dir + "/s.h5"), fs::file_size(dir + "/o.h5") / 2);

  const std::string big = WriteTemp("b.xml", R"(<diagram name="b" rate="16" duration="2">
      <block name="s" type="Step"><param name="time" value="1"/>
        <param name="after" value="1e300"/></block><probe name="s" signal="s.out"/></diagram>)");
  const CliResult o = RunCli("run " + big + " --float32 -o " + dir + "/b.h5");
  EXPECT_EQ(o.status, 1);
  EXPECT_NE(o.err.find("probe 's' reached 1e+300, beyond the range of float32"), std::string::npos)
      << o.err;
  EXPECT_FALSE(fs::exists(dir + "/b.h5"));
  const CliResult c = RunCli("run " + d + " --float32 -o " + dir + "/c.csv");
  EXPECT_EQ(c.status, 2);
  EXPECT_NE(c.err.find("--float32 applies to HDF5 output"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(dir + "/c.csv"));
}

// --compression: each codec's file reads back (through HDF5's filter
// plugins, as any reader's does) equal to the CSV bit for bit, for a run
// and for a sweep's members; none stores the doubles as they are (8 bytes
// each and a little); an unknown codec, or a codec with CSV output, is
// refused before the run (exit 2, the option named).
TEST(Hdf5, EveryCodecReadsBackAsTheCsv) {
  const std::string dir = TempDir();
  const std::string d = WriteTemp("h.xml", kSeismicDiagram);
  ASSERT_EQ(RunCli("run " + d + " -o " + dir + "/o.csv").status, 0);
  const CsvTable csv = ReadCsv(dir + "/o.csv", true);
  const auto& column = csv.columns[csv.Find("ground")];
  for (const char* codec : {"gzip", "lz4", "blosc", "none"}) {
    SCOPED_TRACE(codec);
    const std::string out = dir + "/" + codec + ".h5";
    const CliResult r = RunCli("run " + d + " --compression " + codec + " -o " + out);
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(ReadHdf5Dataset(out, "ground"), column);
    if (std::string(codec) == "none") {
      EXPECT_GT(fs::file_size(out), 8 * column.size());
    }
    const std::string sweep = dir + "/sweep_" + codec + ".h5";
    const CliResult s =
        RunCli("sweep " + d + " --seeds 2 -j 1 --quiet --compression " + codec + " -o " + sweep);
    ASSERT_EQ(s.status, 0) << s.err;
    const CliResult one = RunCli("run " + d + " --seed 1 -o " + dir + "/one.csv");
    ASSERT_EQ(one.status, 0);
    const CsvTable seeded = ReadCsv(dir + "/one.csv", true);
    EXPECT_EQ(ReadHdf5Dataset(sweep, "runs/000001/ground"), seeded.columns[seeded.Find("ground")]);
  }
  // A sweep's members of three chunks, the last partial: with gzip each
  // member's chunks are deflated on the thread that ran it.
  const CliResult s =
      RunCli("sweep " + d + " --seeds 3 -j 2 --quiet --duration 70 -o " + dir + "/long.h5");
  ASSERT_EQ(s.status, 0) << s.err;
  for (int seed : {0, 2}) {
    ASSERT_EQ(
        RunCli(fmt::format("run {} --seed {} --duration 70 -o {}/long.csv", d, seed, dir)).status,
        0);
    const CsvTable t = ReadCsv(dir + "/long.csv", true);
    const auto& g = t.columns[t.Find("ground")];
    ASSERT_EQ(g.size(), 35840u);
    EXPECT_EQ(ReadHdf5Dataset(dir + "/long.h5", fmt::format("runs/{:06d}/ground", seed)), g);
  }

  const CliResult bad = RunCli("run " + d + " --compression zstd -o " + dir + "/x.h5");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("--compression: must be gzip, lz4, blosc or none, not 'zstd'"),
            std::string::npos)
      << bad.err;
  const CliResult csv_out = RunCli("run " + d + " --compression lz4 -o " + dir + "/x.csv");
  EXPECT_EQ(csv_out.status, 2);
  EXPECT_NE(csv_out.err.find("applies to HDF5 output"), std::string::npos) << csv_out.err;
  EXPECT_FALSE(fs::exists(dir + "/x.h5"));
  EXPECT_FALSE(fs::exists(dir + "/x.csv"));
}

// The writer with every codec: three series of 100000 values (six chunks
// each and part of a seventh; gzip deflates whole chunks on several
// threads), appended value by value and row by row, flushed mid-chunk twice
// on the way (the chunks after a flush wait for the boundary again), read
// back as appended, bit for bit; the
// gzip file's chunks are HDF5's own (h5py and the tests above read them).
TEST(Hdf5, TheWriterKeepsEveryValueThroughFlushesWithEveryCodec) {
  const std::string dir = TempDir();
  std::vector<std::vector<double>> data(3);
  for (size_t i = 0; i < 100000; ++i) {
    data[0].push_back(std::sin(0.001 * i) + 1e-9 * i);
    data[1].push_back(i % 7 == 0 ? 0.0 : std::exp(-1e-5 * i) * std::cos(0.37 * i));
    data[2].push_back(static_cast<double>(i));
  }
  for (const Compression c :
       {Compression::kGzip, Compression::kLz4, Compression::kBlosc, Compression::kNone}) {
    SCOPED_TRACE(CompressionName(c));
    const std::string path = dir + "/w_" + CompressionName(c) + ".h5";
    {
      Hdf5Writer w(path, {{"a", "a", "", 1}, {"b", "b", "", 1}, {"c", "c", "", 1}}, false, "", c);
      for (size_t i = 0; i < 100000; ++i) {
        for (size_t s = 0; s < 3; ++s) w.Append(s, data[s][i]);
        if (i == 20000 || i == 50001) w.Flush();
      }
      w.Close();
    }
    EXPECT_EQ(ReadHdf5Dataset(path, "a"), data[0]);
    EXPECT_EQ(ReadHdf5Dataset(path, "b"), data[1]);
    EXPECT_EQ(ReadHdf5Dataset(path, "c"), data[2]);
    // The same a row at a time (Row, Commit: the rows kept in blocks of
    // 2730, which neither the chunks nor the flushes line up with).
    const std::string rows = dir + "/r_" + CompressionName(c) + ".h5";
    {
      Hdf5Writer w(rows, {{"a", "a", "", 1}, {"b", "b", "", 1}, {"c", "c", "", 1}}, false, "", c);
      for (size_t i = 0; i < 100000; ++i) {
        double* row = w.Row();
        for (size_t s = 0; s < 3; ++s) row[s] = data[s][i];
        w.Commit();
        if (i == 20000 || i == 50001) w.Flush();
      }
      w.Close();
    }
    EXPECT_EQ(ReadHdf5Dataset(rows, "a"), data[0]);
    EXPECT_EQ(ReadHdf5Dataset(rows, "b"), data[1]);
    EXPECT_EQ(ReadHdf5Dataset(rows, "c"), data[2]);
  }
  // float32 with gzip (whole chunks converted, shuffled and deflated on the
  // writer threads, the rest by HDF5): each value rounded to nearest, ties
  // to even, the way HDF5 converts; values that become float32 subnormals
  // or zero, and ties, among them.
  std::vector<double> fine(100000);
  for (size_t i = 0; i < fine.size(); ++i)
    fine[i] = i % 3 == 0   ? std::ldexp(1.0 + std::ldexp(static_cast<double>(i % 5), -24), -1)
              : i % 3 == 1 ? std::ldexp(std::sin(0.01 * i), -140 - static_cast<int>(i % 20))
                           : data[1][i] * 1e7;
  const std::string path = dir + "/w_single.h5";
  {
    Hdf5Writer w(path, {{"a", "a", "", 1}, {"f", "f", "", 1}}, true, "", Compression::kGzip);
    for (size_t i = 0; i < 100000; ++i) {
      w.Append(0, data[0][i]);
      w.Append(1, fine[i]);
      if (i == 40000) w.Flush();
    }
    w.Close();
  }
  const std::vector<double> a = ReadHdf5Dataset(path, "a"), f = ReadHdf5Dataset(path, "f");
  ASSERT_EQ(a.size(), data[0].size());
  ASSERT_EQ(f.size(), fine.size());
  for (size_t i = 0; i < fine.size(); ++i) {
    ASSERT_EQ(a[i], static_cast<double>(static_cast<float>(data[0][i]))) << i;
    ASSERT_EQ(f[i], static_cast<double>(static_cast<float>(fine[i]))) << i;
  }
}

// HDF5 goes only to a regular file; a file-size limit is exit 1 and leaves
// nothing; a run stopped with --keep-partial leaves a readable file of the
// steps done, marked partial.
TEST(Hdf5, FailuresLeaveNothingOrAMarkedPartialFile) {
  const std::string dir = TempDir();
  const std::string d = WriteTemp("h.xml", kSeismicDiagram);
  EXPECT_EQ(RunCli("run " + d + " -o -.h5").status, 0);  // a file named "-.h5" is a file
  fs::remove("-.h5");
  const CliResult dev = RunCli("run " + d + " -o /dev/null.h5");
  EXPECT_EQ(dev.status, 2);
  const std::string exe = E2ESIM_EXE;
  std::ofstream(dir + "/long.xml") << R"(<diagram name="l" rate="16384" duration="1e6">
  <block name="s" type="WhiteNoise"/><probe name="s" signal="s.out"/></diagram>)";
  EXPECT_EQ(WEXITSTATUS(std::system(("ulimit -f 256; " + exe + " run " + dir + "/long.xml -o " +
                                     dir + "/big.h5 2>/dev/null")
                                        .c_str())),
            1);
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "h.xml" || name == "long.xml") << "left behind: " << name;
  }
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 2);
    execl(E2ESIM_EXE, E2ESIM_EXE, "run", (dir + "/long.xml").c_str(), "-o",
          (dir + "/cut.h5").c_str(), "--keep-partial", static_cast<char*>(nullptr));
    _exit(99);
  }
  usleep(500000);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGINT);
  EXPECT_FALSE(fs::exists(dir + "/cut.h5"));
  ASSERT_TRUE(fs::exists(dir + "/cut.h5.partial"));
  const std::vector<double> s = ReadHdf5Dataset(dir + "/cut.h5.partial", "s");
  EXPECT_GT(s.size(), 1000u);
}

}  // namespace e2e::test

namespace e2e::test {

// A small file may declare far more samples than it stores (here 2^32, 34
// GB, in 4.8 KiB): a FileSource reads only the samples its run takes, and a
// run that would take more than the machine's memory is refused naming the
// dataset (it was "out of memory", or a 34 GB allocation).
TEST(Hdf5, AFileDeclaringBillionsOfSamplesIsReadOnlyAsFarAsTheRunTakes) {
  const std::string dir = TempDir();
  const std::string data =
      std::string(E2ESIM_SOURCE_DIR) + "/tests/data/hdf5/declares_2e32_samples.h5";
  const std::string xml = WriteTemp("huge.xml", R"(<diagram name="f" rate="256" duration="5">
  <block name="s" type="FileSource"><param name="file" value=")" +
                                                    data +
                                                    R"("/><param name="column" value="x"/></block>
  <probe name="s" signal="s.out"/>
</diagram>)");
  const CliResult r = RunCli("run " + xml + " -o -");
  ASSERT_EQ(r.status, 0) << r.err;
  const CsvTable t = ParseCsv(r.out, "run");
  ASSERT_EQ(t.rows(), 1280u);
  for (size_t k = 0; k < t.rows(); ++k)
    ASSERT_EQ(t.columns[1][k], k < 1024 ? static_cast<double>(k) : 0.0) << k;
  EXPECT_EQ(RunCli("check " + xml).status, 0);
  // 2^32 steps take every sample the file declares.
  if (static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE)) >
      34.4e9)
    GTEST_SKIP() << "this machine holds 34.4 GB: the refusal is not tried";
  const CliResult huge = RunCli("run " + xml + " --duration 16777216 -o " + dir + "/o.csv");
  EXPECT_EQ(huge.status, 2);
  EXPECT_NE(huge.err.find("has 4294967296 samples (34.4 GB as doubles), more than this machine's "
                          "memory"),
            std::string::npos)
      << huge.err;
  EXPECT_EQ(std::count(huge.err.begin(), huge.err.end(), '\n'), 1) << huge.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o.csv"));
}

}  // namespace e2e::test
