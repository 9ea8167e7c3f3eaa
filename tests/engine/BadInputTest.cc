// Every bad input of the engine: exit status 2, one message
// "file:line: error: …", and no output file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/Harness.h"

namespace e2e::test {

struct BadCase {
  const char* name;
  const char* xml;
  int line;          // expected line in diagram.xml (0: in another file of the folder)
  const char* says;  // expected part of the message
  const char* file = "diagram.xml";  // where the error is, when not the diagram
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsWithStatus2AndOneMessageAtTheLine) {
  const BadCase& c = GetParam();
  const std::string dir = TempDir();
  std::ofstream(dir + "/short.csv") << "a\n1\n2\n";
  std::ofstream(dir + "/lib_self.xml") << R"(<library name="l">
  <box name="A"><block name="b" type="B"/></box>
  <box name="B"><block name="a" type="A"/></box>
</library>)";
  std::ofstream(dir + "/good.txt") << "# MODULES M\n# SAMPLING RATE 2048\n"
                                      "M 0 21 1 0 0 a 1 -0.5 0 0 0\n";
  std::ofstream(dir + "/bad.txt") << "# MODULES M\n# SAMPLING RATE 10\n"
                                     "M 0 21 1 0 0 a 1 -0.5 0 zero 0\n";
  std::ofstream(dir + "/asd_bad.csv") << "f,asd\n1,1e-6\n2,oops\n";
  const std::string path = dir + "/diagram.xml";
  std::ofstream(path) << c.xml;
  const CliResult r = RunCli("run " + path + " -o " + dir + "/out.csv");
  EXPECT_EQ(r.status, 2) << r.err;
  // Line 0: the message is about another file of the test's folder.
  const std::string prefix =
      c.line ? dir + "/" + c.file + ":" + std::to_string(c.line) + ": error: " : dir + "/";
  EXPECT_EQ(r.err.rfind(prefix, 0), 0u) << r.err << "(expected " << prefix << ")";
  EXPECT_NE(r.err.find(": error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.says), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.csv"));
  EXPECT_FALSE(std::filesystem::exists(dir + "/out.csv.partial"));
}

#define HEAD "<diagram name=\"d\" rate=\"10\" duration=\"1\">\n"
const BadCase kCases[] = {
    {"MalformedXml", HEAD "<block name=\"a\" type=\"Constant\">\n</diagram>\n", 0, "malformed XML"},
    {"UnknownElement", HEAD "<blok name=\"a\"/>\n</diagram>", 2, "unknown element <blok>"},
    {"UnknownAttribute", HEAD "<block name=\"a\" type=\"Constant\" colour=\"red\"/>\n</diagram>", 2,
     "unknown attribute 'colour'"},
    {"UnknownType", HEAD "<block name=\"a\" type=\"Constnt\"/>\n</diagram>", 2,
     "did you mean 'Constant'"},
    {"UnknownParameter",
     HEAD "<block name=\"a\" type=\"Gain\">\n<param name=\"kk\" value=\"1\"/></block>\n</diagram>",
     3, "'Gain' has no parameter 'kk' (did you mean 'k'?)"},
    {"BadExpression",
     HEAD
     "<block name=\"a\" type=\"Gain\">\n<param name=\"k\" value=\"2*(3\"/></block>\n</diagram>",
     3, "bad expression '2*(3'"},
    {"UndefinedName",
     HEAD "<block name=\"a\" type=\"Gain\">\n<param name=\"k\" value=\"2*q\"/></block>\n</diagram>",
     3, "undefined name 'q'"},
    {"DuplicateBlock",
     HEAD
     "<block name=\"a\" type=\"Constant\"/>\n<block name=\"a\" type=\"Constant\"/>\n</diagram>",
     3, "duplicate block name 'a'"},
    {"ConnectMissingBlock",
     HEAD
     "<block name=\"a\" type=\"Constant\"/>\n<connect from=\"a.out\" to=\"b.in\"/>\n</diagram>",
     3, "no block 'b'"},
    {"ConnectMissingPort",
     HEAD "<block name=\"a\" type=\"Constant\"/><block name=\"g\" type=\"Gain\"><param name=\"k\" "
          "value=\"1\"/></block>\n<connect from=\"a.y\" to=\"g.in\"/>\n</diagram>",
     3, "has no output 'y'"},
    {"InputDrivenTwice",
     HEAD "<block name=\"a\" type=\"Constant\"/><block name=\"g\" type=\"Gain\"><param name=\"k\" "
          "value=\"1\"/></block>\n<connect from=\"a.out\" to=\"g.in\"/>\n<connect "
          "from=\"a.out\" to=\"g.in\"/>\n</diagram>",
     4, "driven twice"},
    {"ProbeOfMissingSignal",
     HEAD
     "<block name=\"a\" type=\"Constant\"/>\n<probe name=\"p\" signal=\"a.nope\"/>\n</diagram>",
     3, "probe of a missing signal 'a.nope'"},
    {"IncludeNotFound", HEAD "<include file=\"nowhere.xml\"/>\n</diagram>", 2,
     "include 'nowhere.xml' not found"},
    {"BoxContainsItself",
     HEAD "<include file=\"lib_self.xml\"/>\n<block name=\"x\" type=\"A\"/>\n</diagram>", 0,
     "contains itself"},
    {"DirectSelfContainingBox",
     HEAD "<box name=\"S\">\n<block name=\"s\" type=\"S\"/></box>\n<block name=\"x\" "
          "type=\"S\"/>\n</diagram>",
     3, "box 'S' contains itself"},
    {"AlgebraicLoop",
     HEAD "<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>\n<connect "
          "from=\"g.out\" to=\"g.in\"/>\n</diagram>",
     3, "algebraic loop: g.out → g.in"},
    {"NonPositiveRate", "<diagram name=\"d\" rate=\"-5\" duration=\"1\">\n</diagram>", 1,
     "rate must be a positive"},
    {"NonPositiveDuration", "<diagram name=\"d\" rate=\"5\" duration=\"0\">\n</diagram>", 1,
     "duration must be a positive"},
    {"MatrixRowsUnequal",
     HEAD "<block name=\"m\" type=\"Matrix\">\n<param name=\"rows\" value=\"1 2; 3\"/></block>\n"
          "</diagram>",
     3, "Matrix rows of unequal length"},
    {"SumSigns",
     HEAD
     "<block name=\"s\" type=\"Sum\">\n<param name=\"signs\" value=\"+*\"/></block>\n</diagram>",
     3, "signs must be made of + and - only"},
    {"FileSourceMissing",
     HEAD "<block name=\"f\" type=\"FileSource\">\n<param name=\"file\" value=\"none.csv\"/>"
          "<param name=\"column\" value=\"a\"/></block>\n</diagram>",
     3, "not found"},
    {"FileSourceMissingColumn",
     HEAD "<block name=\"f\" type=\"FileSource\"><param name=\"file\" value=\"short.csv\"/>\n"
          "<param name=\"column\" value=\"zz\"/></block>\n</diagram>",
     3, "has no column 'zz'"},
    {"FileSourceShorterThanRun",
     HEAD "<block name=\"f\" type=\"FileSource\">\n<param name=\"file\" value=\"short.csv\"/>"
          "<param name=\"column\" value=\"a\"/></block>\n</diagram>",
     3, "has 2 rows; the run needs 10"},
    {"FileSourceUnreadable",
     HEAD "<block name=\"f\" type=\"FileSource\">\n<param name=\"file\" value=\".\"/>"
          "<param name=\"column\" value=\"a\"/></block>\n</diagram>",
     3, "not found"},
    // Filters.
    {"FilterMalformedRootList",
     HEAD "<block name=\"f\" type=\"Filter\">\n<param name=\"poles\" value=\"1,2\"/>"
          "</block>\n</diagram>",
     3, "bad expression '1,2'"},
    {"FilterLoneComplexRoot",
     HEAD "<block name=\"f\" type=\"Filter\">\n<param name=\"poles\" value=\"1+2i 3\"/>"
          "</block>\n</diagram>",
     3, "must come with its conjugate"},
    {"FilterMoreZerosThanPoles",
     HEAD "<block name=\"f\" type=\"Filter\"><param name=\"zeros\" value=\"1 2\"/>\n"
          "<param name=\"poles\" value=\"3\"/></block>\n</diagram>",
     3, "more zeros than poles"},
    {"FilterNonFiniteCoefficient",
     HEAD "<block name=\"f\" type=\"Filter\">\n<param name=\"sos\" value=\"1 0 0 1 1/0 0\"/>"
          "</block>\n</diagram>",
     3, "not a finite number"},
    {"FilterUnparseableDesign",
     HEAD "<block name=\"f\" type=\"Filter\">\n<param name=\"design\" "
          "value=\"zpk([1],[10],1,&quot;n&quot;)*gian(2)\"/></block>\n</diagram>",
     3, "at character 21: unknown design function 'gian'"},
    {"FotonFileMissing",
     HEAD "<block name=\"f\" type=\"Filter\">\n<param name=\"foton\" value=\"none.txt\"/>"
          "</block>\n</diagram>",
     3, "foton file"},
    {"FotonFileMalformed",
     "<diagram name=\"d\" rate=\"10\" duration=\"1\">\n<block name=\"f\" type=\"Filter\">"
     "<param name=\"foton\" value=\"bad.txt\"/><param name=\"module\" value=\"M\"/>"
     "<param name=\"sections\" value=\"1\"/></block>\n</diagram>",
     3, "'zero' is not a finite number", "bad.txt"},
    {"FotonWrongSamplingRate",
     "<diagram name=\"d\" rate=\"16384\" duration=\"1\">\n<block name=\"f\" type=\"Filter\">"
     "\n<param name=\"foton\" value=\"good.txt\"/><param name=\"module\" value=\"M\"/>"
     "<param name=\"sections\" value=\"1\"/></block>\n</diagram>",
     3, "samples module 'M' at 2048 Hz, the diagram at 16384 Hz"},
    {"FotonSectionOutside1To10",
     "<diagram name=\"d\" rate=\"2048\" duration=\"1\">\n<block name=\"f\" type=\"Filter\">"
     "<param name=\"foton\" value=\"good.txt\"/><param name=\"module\" value=\"M\"/>\n"
     "<param name=\"sections\" value=\"1 11\"/></block>\n</diagram>",
     3, "section index 11 is outside 1–10"},
    {"FotonEmptySection",
     "<diagram name=\"d\" rate=\"2048\" duration=\"1\">\n<block name=\"f\" type=\"Filter\">"
     "<param name=\"foton\" value=\"good.txt\"/><param name=\"module\" value=\"M\"/>\n"
     "<param name=\"sections\" value=\"2\"/></block>\n</diagram>",
     3, "FM2 of module 'M' is empty"},
    {"FotonMissingModule",
     "<diagram name=\"d\" rate=\"2048\" duration=\"1\">\n<block name=\"f\" type=\"Filter\">"
     "<param name=\"foton\" value=\"good.txt\"/>\n<param name=\"module\" value=\"Q\"/>"
     "<param name=\"sections\" value=\"1\"/></block>\n</diagram>",
     3, "no module 'Q'"},
    // The mirror.
    {"RigidBodyNegativeMass",
     HEAD "<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" value=\"SOS\"/>\n"
          "<param name=\"m\" value=\"-1\"/></block>\n</diagram>",
     3, "m is -1, outside its range (0, inf)"},
    {"RigidBodyNegativeLength",
     HEAD "<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" value=\"LOS\"/>\n"
          "<param name=\"l\" value=\"-0.4\"/></block>\n</diagram>",
     3, "l is -0.4, outside its range (0, inf)"},
    {"RigidBodyUnknownPreset",
     HEAD "<block name=\"m\" type=\"RigidBody\">\n<param name=\"preset\" value=\"XOS\"/>"
          "</block>\n</diagram>",
     3, "preset must be \"SOS\" or \"LOS\", not \"XOS\""},
    {"RigidBodyBNotBelowL",
     HEAD "<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" value=\"SOS\"/>\n"
          "<param name=\"b\" value=\"0.3\"/></block>\n</diagram>",
     3, "must be smaller than l"},
    {"RigidBodyNoGeometry",
     HEAD "<block name=\"m\" type=\"RigidBody\">\n<param name=\"m\" value=\"1\"/>"
          "</block>\n</diagram>",
     2, "give preset"},
    // Seismic noise.
    {"SeismicNonPositiveFrequency",
     HEAD "<block name=\"n\" type=\"SeismicNoise\">\n<param name=\"asd\" "
          "value=\"0:1e-6 1:1e-7\"/></block>\n</diagram>",
     3, "ASD frequencies must be positive"},
    {"SeismicNonIncreasingFrequency",
     HEAD "<block name=\"n\" type=\"SeismicNoise\">\n<param name=\"asd\" "
          "value=\"2:1e-6 1:1e-7\"/></block>\n</diagram>",
     3, "must increase strictly"},
    {"SeismicNegativeAsd",
     HEAD "<block name=\"n\" type=\"SeismicNoise\">\n<param name=\"asd\" "
          "value=\"1:-1e-6\"/></block>\n</diagram>",
     3, "must not be negative"},
    {"SeismicUnknownModel",
     HEAD "<block name=\"n\" type=\"SeismicNoise\">\n<param name=\"model\" "
          "value=\"NMNM\"/></block>\n</diagram>",
     3, "model must be \"NLNM\" or \"NHNM\", not \"NMNM\""},
    {"SeismicMissingAsdFile",
     HEAD "<block name=\"n\" type=\"SeismicNoise\">\n<param name=\"asd_file\" "
          "value=\"nofile.csv\"/></block>\n</diagram>",
     3, "not found"},
    {"SeismicMalformedAsdFile",
     HEAD "<block name=\"n\" type=\"SeismicNoise\">\n<param name=\"asd_file\" "
          "value=\"asd_bad.csv\"/></block>\n</diagram>",
     3, "'oops' in column 'asd' is not a finite number", "asd_bad.csv"},
    {"SeismicBothAsdAndFile",
     HEAD "<block name=\"n\" type=\"SeismicNoise\"><param name=\"asd\" value=\"1:1\"/>\n"
          "<param name=\"asd_file\" value=\"asd_bad.csv\"/></block>\n</diagram>",
     3, "only one of asd, asd_file and model"},
    // Events, rates and probe intervals (wave 2).
    {"EventOutsideTheRun",
     HEAD "<param name=\"c\" value=\"1\"/><block name=\"a\" type=\"Constant\"><param "
          "name=\"value\" value=\"c\"/></block>\n<event time=\"3\" set=\"c=2\"/>\n</diagram>",
     3, "the event's time 3 s is outside the run (0 to 1 s)"},
    {"EventOnAnUnknownParameter",
     HEAD "<block name=\"a\" type=\"Constant\"/>\n<event time=\"0.5\" set=\"nosuch=2\"/>\n"
          "</diagram>",
     3, "no parameter 'nosuch'"},
    {"EventAtATimeThatIsNotANumber",
     HEAD "<block name=\"a\" type=\"Constant\"/>\n<event time=\"soon\" set=\"c=2\"/>\n"
          "</diagram>",
     3, "undefined name 'soon'"},
    {"EventChangingABlocksRate",
     HEAD "<param name=\"r\" value=\"10\"/><block name=\"a\" type=\"Constant\" rate=\"r\"/>\n"
          "<event time=\"0.5\" set=\"r=5\"/>\n</diagram>",
     3, "changes the rate of 'a'"},
    {"BlockRateNotDividingTheDiagrams",
     HEAD "<block name=\"a\" type=\"Constant\" rate=\"3\"/>\n</diagram>", 2,
     "does not divide the diagram's rate 10 Hz"},
    {"ProbeEveryZero",
     HEAD "<block name=\"a\" type=\"Constant\"/>\n<probe signal=\"a.out\" every=\"0\"/>\n"
          "</diagram>",
     3, "every must be a whole number of steps from 1"},
    {"ProbeEveryFraction",
     HEAD "<block name=\"a\" type=\"Constant\"/>\n<probe signal=\"a.out\" every=\"1.5\"/>\n"
          "</diagram>",
     3, "every must be a whole number of steps from 1"},
    {"DecimateFactorZero",
     HEAD "<block name=\"a\" type=\"Constant\"/><block name=\"d\" type=\"Decimate\"><param "
          "name=\"factor\" value=\"0\"/><param name=\"filter\" value=\"none\"/></block>\n"
          "<connect from=\"a.out\" to=\"d.in\"/>\n</diagram>",
     2, "factor is 0, outside its range [1, 1048576]"},
};
#undef HEAD

INSTANTIATE_TEST_SUITE_P(Engine, BadInput, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(CommandLine, BadSetIsExitStatus2) {
  const std::string path = WriteTemp("d.xml", R"(<diagram name="d" rate="10" duration="1">
      <block name="a" type="Constant"/></diagram>)");
  EXPECT_EQ(RunCli("run " + path + " --set nothing=1").status, 2);
  EXPECT_EQ(RunCli("run " + path + " --set a.nothing=1").status, 2);
  EXPECT_EQ(RunCli("run " + path + " --set a.value").status, 2);
  EXPECT_EQ(RunCli("run " + path + " --bogus").status, 2);
  EXPECT_EQ(RunCli("run " + path + " --set a.value=4").status, 0);
}

TEST(CommandLine, RunWritesHeaderAndFullPrecisionRows) {
  const std::string path = WriteTemp("d.xml", R"(<diagram name="d" rate="3" duration="1">
      <block name="a" type="Constant"><param name="value" value="1/3"/></block>
      <probe name="third" signal="a.out"/></diagram>)");
  const CliResult r = RunCli("run " + path);
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out,
            "t,third\n0,0.33333333333333331\n0.33333333333333331,0.33333333333333331\n"
            "0.66666666666666663,0.33333333333333331\n");
}

TEST(CommandLine, CheckPrintsOrderAndWarnsOfUnconnectedInputs) {
  const std::string path = WriteTemp("d.xml", R"(<diagram name="d" rate="3" duration="1">
      <block name="g" type="Gain"><param name="k" value="1"/></block></diagram>)");
  const CliResult r = RunCli("check " + path);
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("g"), std::string::npos);
  EXPECT_NE(r.err.find("warning: input 'g.in' is not connected"), std::string::npos) << r.err;
}

// An input left open in a box's definition warns once, with the count of
// the other instances, not once per instance.
TEST(CommandLine, AnOpenInputOfABoxWarnsOnceForAllItsInstances) {
  std::string xml = R"(<diagram name="d" rate="3" duration="1">
      <box name="B"><block name="g" type="Gain"><param name="k" value="1"/></block>
        <block name="s" type="Sum"><param name="signs" value="++"/></block>
        <connect from="g.out" to="s.in1"/></box>)";
  for (int i = 0; i < 5; ++i) xml += "<block name=\"b" + std::to_string(i) + "\" type=\"B\"/>";
  const std::string path = WriteTemp("d.xml", xml + "</diagram>");
  const CliResult r = RunCli("check " + path);
  EXPECT_EQ(r.status, 0);
  auto count = [&](const std::string& what) {
    size_t n = 0;
    for (size_t at = r.err.find(what); at != std::string::npos; at = r.err.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("warning:"), 2u) << r.err;  // g.in and s.in2, once each
  EXPECT_NE(r.err.find(":2: warning: input 'b0.g.in' is not connected; it reads 0 (the same in 4 "
                       "other instances: 'b1.g.in', 'b2.g.in', …)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("input 'b0.s.in2' is not connected; it reads 0 (the same in 4 other"),
            std::string::npos)
      << r.err;
  // Two blocks written on one line are two warnings.
  const std::string two = WriteTemp(
      "two.xml",
      R"(<diagram name="d" rate="3" duration="1"><block name="a" type="Gain"><param name="k" value="1"/></block><block name="b" type="Gain"><param name="k" value="1"/></block></diagram>)");
  const CliResult r2 = RunCli("check " + two);
  EXPECT_NE(r2.err.find("input 'a.in' is not connected; it reads 0\n"), std::string::npos)
      << r2.err;
  EXPECT_NE(r2.err.find("input 'b.in' is not connected; it reads 0\n"), std::string::npos)
      << r2.err;
}

TEST(CommandLine, ListPrintsTheCatalogue) {
  const CliResult r = RunCli("list Matrix");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("rows"), std::string::npos);
  EXPECT_EQ(RunCli("list Matrx").status, 2);
}

// A box of the library is listed as a primitive is: its file, its ports
// with the units of the primitive ports they stand for, its parameters
// with their defaults and ranges.
TEST(CommandLine, ListPrintsABoxOfTheLibrary) {
  const CliResult r = RunCli("list QuadSuspension");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("QuadSuspension\n  a box of multistage.xml (<include "
                        "file=\"multistage.xml\"/>)",
                        0),
            0u)
      << r.out;
  EXPECT_NE(r.out.find("inputs:  x_sp [m], yaw_sp [rad], F_tm [N]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("x_tm [m]"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("c_x            (default 200)"), std::string::npos) << r.out;
  const CliResult arm = RunCli("list SuspendedArm");
  ASSERT_EQ(arm.status, 0) << arm.err;
  EXPECT_NE(arm.out.find("optical: in, trans"), std::string::npos) << arm.out;
  EXPECT_NE(arm.out.find("length         (default 3994.5) range (0, inf)"), std::string::npos)
      << arm.out;
  const CliResult typo = RunCli("list Quadsuspension");
  EXPECT_EQ(typo.status, 2);
  EXPECT_NE(typo.err.find("did you mean 'QuadSuspension'?"), std::string::npos) << typo.err;
  // The whole catalogue ends with every box of the library.
  const CliResult all = RunCli("list");
  ASSERT_EQ(all.status, 0);
  const size_t boxes = all.out.find("Boxes of the library");
  ASSERT_NE(boxes, std::string::npos);
  for (const char* name :
       {"\nSuspensionSOS\n", "\nQuadSuspension\n", "\nDRFPMI\n", "\nTripleOptic\n"})
    EXPECT_NE(all.out.find(name, boxes), std::string::npos) << name;
}

}  // namespace e2e::test
