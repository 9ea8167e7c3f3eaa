// The bad-input catalogue: every case is a command a user could type, on
// files a user could write. Each must end with its exit status (2 for bad
// input, 1 for a failure while running, 128+n for a signal), exactly one
// error line that starts where the mistake is and names it, and no output
// file — not under its name and not as a temporary file beside it.
// (tests/engine/BadInputTest.cc holds the first part of the catalogue.)
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "engine/analysis/Linearize.h"
#include "engine/io/Hdf5.h"
#include "tests/Harness.h"

namespace e2e::test {

namespace fs = std::filesystem;

namespace {

struct Case {
  const char* name;
  const char* diagram;  // written as $D/d.xml ("" for none)
  const char* args;     // $D: the case's folder
  int status;
  const char* where;  // the error line starts with this ($D replaced)
  const char* says;   // and contains this
};

std::string Replace(std::string s, const std::string& dir) {
  for (size_t at; (at = s.find("$D")) != std::string::npos;) s.replace(at, 2, dir);
  return s;
}

// Files every case may use.
void WriteFiles(const std::string& dir) {
  std::ofstream(dir + "/data.csv") << "t,a,b\n0,1,2\n1,2,3\n2,3,4\n";
  std::ofstream(dir + "/nan.csv") << "t,a\n0,1\n1,nan\n2,3\n";
  std::ofstream(dir + "/inf.csv") << "t,a\n0,1\n1,inf\n2,3\n";
  std::ofstream(dir + "/empty_field.csv") << "t,a\n0,1\n1,\n2,3\n";
  std::ofstream(dir + "/ragged.csv") << "t,a\n0,1\n1,2,3\n";
  std::ofstream(dir + "/headeronly.csv") << "t,a\n";
  std::ofstream(dir + "/blank.csv") << "\n\n";
  std::ofstream(dir + "/huge.csv") << "t,a\n0,1e999\n";
  std::ofstream(dir + "/run.csv") << "t,x\n0,1\n0.1,2\n0.2,3\n0.3,4\n0.4,5\n0.5,6\n0.6,7\n0.7,8\n"
                                     "0.8,9\n0.9,10\n1,11\n1.1,12\n";
  std::ofstream(dir + "/uneven.csv") << "t,x\n0,1\n0.1,2\n0.3,3\n0.4,4\n0.5,5\n0.6,6\n0.7,7\n"
                                        "0.8,8\n0.9,9\n";
  std::ofstream(dir + "/f.csv") << "f,mag\n1,2\n2,3\n";
  std::ofstream(dir + "/lib.xml") << "<library name=\"l\"><box name=\"B\"><param name=\"k\" "
                                     "value=\"1\"/><input name=\"in\"/><output name=\"out\"/>"
                                     "<block name=\"g\" type=\"Gain\"><param name=\"k\" "
                                     "value=\"k\"/></block><connect from=\"in\" to=\"g.in\"/>"
                                     "<connect from=\"g.out\" to=\"out\"/></box></library>\n";
  std::ofstream(dir + "/wire.xml") << "<library name=\"w\"><box name=\"W\"><input name=\"in\"/>"
                                      "<output name=\"out\"/><connect from=\"in\" to=\"out\"/>"
                                      "</box></library>\n";
  std::ofstream(dir + "/self.xml")
      << "<library name=\"s\"><include file=\"self.xml\"/></library>\n";
  std::ofstream(dir + "/ping.xml")
      << "<library name=\"p\"><include file=\"pong.xml\"/></library>\n";
  std::ofstream(dir + "/pong.xml")
      << "<library name=\"p\"><include file=\"ping.xml\"/></library>\n";
  std::ofstream(dir + "/notlib.xml") << "<diagram name=\"x\"/>\n";
  // The start of an executable: control bytes, NULs, and a '<' among them.
  const char binary[] =
      "\x7f"
      "ELF\x02\x01\x01\0\0\0<\x01\x02>";
  std::ofstream(dir + "/bin.xml") << std::string(binary, sizeof binary - 1);
  std::ofstream(dir + "/asd.csv") << "f,asd\n1,1e-6\n10,1e-8\n";
  std::ofstream(dir + "/asd_neg.csv") << "f,asd\n1,1e-6\n10,-1e-8\n";
  std::ofstream(dir + "/foton.txt") << "# MODULES M\n# SAMPLING RATE 1024\n"
                                       "M 0 21 1 0 0 a 1 -0.5 0 0 0\n";
  std::ofstream(dir + "/foton_bad.txt") << "# MODULES M\n# SAMPLING RATE 1024\n"
                                           "M 0 21 1 0 0 a 1 -0.5 0 zero 0\n";
  std::ofstream(dir + "/foton_type.txt") << "# MODULES M\n# SAMPLING RATE 1024\n"
                                            "M 0 1e30 1 0 0 a 1 -0.5 0 0 0\n";
  std::ofstream(dir + "/foton_timeout.txt") << "# MODULES M\n# SAMPLING RATE 1024\n"
                                               "M 0 24 1 0 1e12 a 1 -0.5 0 0 0\n";
  std::ofstream(dir + "/ss_bad.json") << "{\"rate\": 1024,\n \"A\": [[1, 2],\n [3\n";
  std::ofstream(dir + "/ss_rate.json") << "{\"rate\": 2048, \"A\": [], \"B\": [], \"C\": [], "
                                          "\"D\": [[1]]}\n";
  std::ofstream(dir + "/ss_ragged.json") << "{\"rate\": 1024, \"A\": [[1, 2], [3]], \"B\": [], "
                                            "\"C\": [], \"D\": [[1]]}\n";
  fs::create_directory(dir + "/folder");
  // A small HDF5 file of matrices (what `e2esim linearize -o ss.h5` writes).
  WriteHdf5Arrays(dir + "/ss.h5",
                  {{"A", 1, 2, {1, 2}}, {"B", 1, 1, {3}}, {"C", 1, 1, {4}}, {"D", 1, 1, {5}}}, {},
                  {{"dt", 0.1}});
}

#define D(body) "<diagram name=\"d\" rate=\"1024\" duration=\"0.1\">\n" body "\n</diagram>\n"
#define C1 "<block name=\"c\" type=\"Constant\"/><probe name=\"c\" signal=\"c.out\"/>"
#define RUN "run $D/d.xml -o $D/out.csv"
#define AT2 "$D/d.xml:2: error: "
#define CMD "e2esim: error: "

const Case kCases[] = {
    // XML
    {"EmptyFile", "", RUN, 2, "$D/d.xml:1: error: ", "malformed XML"},
    {"BinaryFile", nullptr, "run $D/bin.xml -o $D/out.csv", 2, "$D/bin.xml:1: error: ", "XML"},
    {"RootNotDiagram", "<library name=\"l\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "root element must be <diagram>"},
    {"TextInDiagram", D("hello"), RUN, 2, AT2, "unexpected text 'hello'"},
    {"ElementInsideParam", D("<param name=\"a\" value=\"1\"><x/></param>"), RUN, 2, AT2,
     "unexpected <x> inside <param>"},
    {"ElementInsideConnect", D(C1 "<connect from=\"c.out\" to=\"c.out\"><why/></connect>"), RUN, 2,
     AT2, "unexpected <why> inside <connect>"},
    {"ElementInsideProbe",
     D("<block name=\"c\" type=\"Constant\"/><probe name=\"p\" "
       "signal=\"c.out\"><every/></probe>"),
     RUN, 2, AT2, "unexpected <every> inside <probe>"},
    {"ElementInsideBlockParam",
     D("<block name=\"c\" type=\"Constant\"><param name=\"value\" "
       "value=\"1\"><y/></param></block>"),
     RUN, 2, AT2, "unexpected <y> inside <param>"},
    {"ElementInsideInclude", D("<include file=\"lib.xml\"><z/></include>"), RUN, 2, AT2,
     "unexpected <z> inside <include>"},
    {"RateAndDt", "<diagram name=\"d\" rate=\"10\" dt=\"0.1\" duration=\"1\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "either rate or dt"},
    {"BadName", D("<block name=\"1a\" type=\"Constant\"/>"), RUN, 2, AT2, "not a valid name"},
    {"BlockWithoutType", D("<block name=\"a\"/>"), RUN, 2, AT2, "needs type="},
    {"ParamWithoutValue", D("<param name=\"a\"/>"), RUN, 2, AT2, "needs value="},
    {"ConnectWithoutTo", D(C1 "<connect from=\"c.out\"/>"), RUN, 2, AT2, "needs to="},
    {"ProbeWithoutSignal", D("<probe name=\"p\"/>"), RUN, 2, AT2, "needs signal="},
    {"InputInDiagram", D("<input name=\"in\"/>"), RUN, 2, AT2, "unknown element <input>"},
    {"UnknownElementInBlock", D("<block name=\"c\" type=\"Constant\"><value/></block>"), RUN, 2,
     AT2, "unknown element <value> in <block>"},
    {"UnknownAttributeOfProbe", D(C1 "<probe name=\"q\" signal=\"c.out\" colour=\"red\"/>"), RUN, 2,
     AT2, "unknown attribute 'colour'"},
    {"DuplicateProbe", D(C1 "<probe name=\"c\" signal=\"c.out\"/>"), RUN, 2, AT2,
     "duplicate probe name 'c'"},
    {"ProbeOfInput",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"
       "<probe name=\"p\" signal=\"g.in\"/>"),
     RUN, 2, AT2, "is an input"},
    {"ConnectFromInput",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"
       "<block name=\"h\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"
       "<connect from=\"g.in\" to=\"h.in\"/>"),
     RUN, 2, AT2, "has no output 'in'"},
    {"ConnectToOutput",
     D(C1 "<block name=\"e\" type=\"Constant\"/><connect from=\"c.out\" "
          "to=\"e.out\"/>"),
     RUN, 2, AT2, "has no input 'out'"},
    {"ConnectWithoutPort", D(C1 "<connect from=\"c\" to=\"c.in\"/>"), RUN, 2, AT2,
     "needs the form BLOCK.PORT"},
    // Includes
    {"IncludeItself",
     "<diagram name=\"d\" rate=\"10\" duration=\"1\">\n<include file=\"d.xml\"/>"
     "</diagram>",
     RUN, 2, AT2, "includes itself"},
    {"LibraryIncludesItself", D("<include file=\"self.xml\"/>"), RUN, 2,
     "$D/self.xml:1: error: ", "includes itself"},
    {"IncludeCycle", D("<include file=\"ping.xml\"/>"), RUN, 2,
     "$D/pong.xml:1: error: ", "includes itself ("},
    {"IncludeDiagram", D("<include file=\"notlib.xml\"/>"), RUN, 2,
     "$D/notlib.xml:1: error: ", "must be a <library>"},
    {"IncludeFolder", D("<include file=\"folder\"/>"), RUN, 2, AT2, "not found"},
    {"BoxDefinedTwice", D("<include file=\"lib.xml\"/><box name=\"B\"/>"), RUN, 2, AT2,
     "defined twice"},
    // Parameters and expressions
    {"SelfReference",
     D("<param name=\"a\" value=\"a\"/>" C1 "<param name=\"b\" value=\"a\"/>"
       "<block name=\"k\" type=\"Constant\"><param name=\"value\" value=\"b\"/>"
       "</block>"),
     RUN, 2, AT2, "defined through itself"},
    {"MutualReference",
     D("<param name=\"a\" value=\"b\"/>\n<param name=\"b\" value=\"a\"/>"
       "<block name=\"k\" type=\"Constant\"><param name=\"value\" value=\"a\"/>"
       "</block>"),
     RUN, 2, "$D/d.xml:", "defined through itself"},
    {"TextSelfReference",
     D("<param name=\"p\" value=\"p\"/><block name=\"m\" type=\"RigidBody\">"
       "<param name=\"preset\" value=\"p\"/></block>"),
     RUN, 2, AT2, "defined through itself"},
    {"BoxDefaultSelfReference",
     D("<box name=\"S\"><param name=\"k\" value=\"k\"/>"
       "<block name=\"g\" type=\"Constant\"><param name=\"value\" "
       "value=\"k\"/></block></box><block name=\"s\" type=\"S\"/>"),
     RUN, 2, AT2, "defined through itself"},
    {"SetSelfReference",
     D("<param name=\"gain\" value=\"1\"/><block name=\"k\" type=\"Constant\">"
       "<param name=\"value\" value=\"gain\"/></block>"),
     RUN " --set gain=gain", 2, CMD "--set gain: ", "defined through itself"},
    {"LiteralOutOfRange",
     D("<block name=\"k\" type=\"Constant\"><param name=\"value\" "
       "value=\"1e999\"/></block>"),
     RUN, 2, AT2, "out of range"},
    {"RateOutOfRange", "<diagram name=\"d\" rate=\"1e999\" duration=\"1\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "out of range"},
    {"DivisionByZero",
     D("<block name=\"k\" type=\"Constant\"><param name=\"value\" "
       "value=\"1/0\"/></block>"),
     RUN, 2, AT2, "not a finite number"},
    {"SqrtOfNegative",
     D("<block name=\"k\" type=\"Constant\"><param name=\"value\" "
       "value=\"sqrt(-1)\"/></block>"),
     RUN, 2, AT2, "not a finite number"},
    {"TwoValues",
     D("<block name=\"k\" type=\"Constant\"><param name=\"value\" value=\"1,2\"/>"
       "</block>"),
     RUN, 2, AT2, "one value expected"},
    {"EmptyNumber",
     D("<block name=\"k\" type=\"Constant\"><param name=\"value\" value=\" \"/>"
       "</block>"),
     RUN, 2, AT2, "empty value"},
    {"UnbalancedParenthesis",
     D("<block name=\"k\" type=\"Constant\"><param name=\"value\" "
       "value=\"(1\"/></block>"),
     RUN, 2, AT2, "bad expression"},
    {"ParamGivenTwice",
     D("<block name=\"k\" type=\"Constant\"><param name=\"value\" value=\"1\"/>"
       "<param name=\"value\" value=\"2\"/></block>"),
     RUN, 2, AT2, "given twice"},
    {"IntegerNotWhole",
     D("<block name=\"z\" type=\"Delay\"><param name=\"samples\" "
       "value=\"1.5\"/></block>"),
     RUN, 2, AT2, "whole number"},
    {"IntegerHuge",
     D("<block name=\"z\" type=\"Delay\"><param name=\"samples\" "
       "value=\"1e30\"/></block>"),
     RUN, 2, AT2, "samples is 1e+30, outside its range [1, 1000000]"},
    {"UnknownBoxParameter",
     D("<include file=\"lib.xml\"/><block name=\"b\" type=\"B\">"
       "<param name=\"kk\" value=\"1\"/></block>"),
     RUN, 2, AT2, "did you mean 'k'"},
    {"UseSiteNameUndefined",
     D("<include file=\"lib.xml\"/><block name=\"b\" type=\"B\">"
       "<param name=\"k\" value=\"nothing\"/></block>"),
     RUN, 2, AT2, "undefined name 'nothing'"},
    // Boxes and wiring
    {"PortLoopThroughBox",
     D("<include file=\"wire.xml\"/><block name=\"w\" type=\"W\"/>"
       "<connect from=\"w.out\" to=\"w.in\"/>"),
     RUN, 2, AT2, "a loop of connections through box ports"},
    {"PortLoopThroughTwoBoxes",
     D("<include file=\"wire.xml\"/><block name=\"a\" type=\"W\"/><block name=\"b\" type=\"W\"/>"
       "<connect from=\"a.out\" to=\"b.in\"/><connect from=\"b.out\" to=\"a.in\"/>"),
     RUN, 2, AT2, "a loop of connections through box ports"},
    {"BoxMissingInput",
     D("<include file=\"lib.xml\"/><block name=\"b\" type=\"B\"/>" C1
       "<connect from=\"c.out\" to=\"b.inn\"/>"),
     RUN, 2, AT2, "has no input 'inn'"},
    {"BoxConnectToUnknownPort",
     D("<box name=\"X\"><output name=\"o\"/><connect from=\"q\" "
       "to=\"o\"/></box><block name=\"x\" type=\"X\"/>"),
     RUN, 2, AT2, "has no input 'q'"},
    {"AlgebraicLoopOfGains",
     D("<block name=\"a\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"
       "<block name=\"b\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"
       "<connect from=\"a.out\" to=\"b.in\"/><connect from=\"b.out\" to=\"a.in\"/>"),
     RUN, 2, AT2, "algebraic loop"},
    {"TrapezoidIntegratorLoop",
     D("<block name=\"i\" type=\"Integrator\"><param name=\"method\" value=\"trapezoid\"/></block>"
       "<connect from=\"i.out\" to=\"i.in\"/>"),
     RUN, 2, AT2, "algebraic loop"},
    // Timing
    {"NegativeDurationInCheck", "<diagram name=\"d\" rate=\"10\" duration=\"-1\"/>",
     "check $D/d.xml", 2, "$D/d.xml:1: error: ", "duration must be a positive"},
    {"DurationTooLong", "<diagram name=\"d\" rate=\"100\" duration=\"1e17\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "more than a run may take"},
    {"DurationHuge", "<diagram name=\"d\" rate=\"10\" duration=\"1e300\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "more than a run may take"},
    {"DurationShorterThanAStep", "<diagram name=\"d\" rate=\"10\" duration=\"0.01\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "shorter than one step"},
    {"NoDuration", "<diagram name=\"d\" rate=\"10\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "no duration"},
    {"DtZero", "<diagram name=\"d\" dt=\"0\" duration=\"1\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "dt must be positive"},
    {"RateAboveLimit", "<diagram name=\"d\" rate=\"1e15\" duration=\"1\"/>", RUN, 2,
     "$D/d.xml:1: error: ", "above the most"},
    {"CommandLineDurationInf", D(C1), RUN " --duration inf", 2,
     CMD "--duration: ", "positive, finite"},
    {"CommandLineDurationNegative", D(C1), RUN " --duration -3", 2,
     CMD "--duration: ", "positive, finite"},
    {"CommandLineRateHuge", D(C1), RUN " --rate 1e300", 2, CMD "--rate: ", "above the most"},
    {"CommandLineRateZero", D(C1), RUN " --rate 0", 2, CMD "--rate: ", "positive, finite"},
    {"CommandLineHugeStepCount", D(C1), RUN " --duration 1e17", 2,
     CMD "--duration: ", "more than a run may take"},
    {"EveryHuge",
     D("<block name=\"c\" type=\"Constant\"/><probe name=\"p\" signal=\"c.out\" "
       "every=\"1e30\"/>"),
     RUN, 2, AT2, "every must be a whole number"},
    {"EveryFraction",
     D("<block name=\"c\" type=\"Constant\"/><probe name=\"p\" signal=\"c.out\" "
       "every=\"2.5\"/>"),
     RUN, 2, AT2, "every must be a whole number"},
    {"EveryZero",
     D("<block name=\"c\" type=\"Constant\"/><probe name=\"p\" signal=\"c.out\" "
       "every=\"0\"/>"),
     RUN, 2, AT2, "every must be a whole number"},
    // Primitives' parameters
    {"SineWithoutFrequency", D("<block name=\"s\" type=\"Sine\"/>"), RUN, 2, AT2,
     "needs parameter 'frequency'"},
    {"GainWithoutK", D("<block name=\"g\" type=\"Gain\"/>"), RUN, 2, AT2, "needs parameter 'k'"},
    {"MatrixEmpty",
     D("<block name=\"m\" type=\"Matrix\"><param name=\"rows\" value=\";\"/>"
       "</block>"),
     RUN, 2, AT2, "at least one entry"},
    {"MatrixBadEntry",
     D("<block name=\"m\" type=\"Matrix\"><param name=\"rows\" value=\"1 x\"/>"
       "</block>"),
     RUN, 2, AT2, "undefined name 'x'"},
    {"SumEmptySigns",
     D("<block name=\"s\" type=\"Sum\"><param name=\"signs\" value=\"\"/>"
       "</block>"),
     RUN, 2, AT2, "at least one"},
    {"DelayZero",
     D("<block name=\"z\" type=\"Delay\"><param name=\"samples\" value=\"0\"/>"
       "</block>"),
     RUN, 2, AT2, "samples is 0, outside its range [1, 1000000]"},
    {"DelayTooLong",
     D("<block name=\"z\" type=\"Delay\"><param name=\"samples\" value=\"2e6\"/>"
       "</block>"),
     RUN, 2, AT2, "samples is 2000000, outside its range [1, 1000000]"},
    {"RateDoesNotDivide",
     D("<block name=\"g\" type=\"Gain\" rate=\"300\"><param name=\"k\" value=\"1\"/></block>"), RUN,
     2, AT2, "does not divide the diagram's rate 1024 Hz (the nearest that does: 341.333333 Hz)"},
    {"RateFasterThanTheDiagram",
     D("<block name=\"g\" type=\"Gain\" rate=\"2048\"><param name=\"k\" value=\"1\"/></block>"),
     RUN, 2, AT2, "(it is faster)"},
    {"RateNotPositive",
     D("<block name=\"g\" type=\"Gain\" rate=\"-8\"><param name=\"k\" value=\"1\"/></block>"), RUN,
     2, AT2, "must be a positive number of Hz"},
    {"RampNegativeTime",
     D("<block name=\"r\" type=\"Ramp\"><param name=\"duration\" value=\"-1\"/></block>"), RUN, 2,
     AT2, "duration is -1, outside its range [0, inf)"},
    {"AdcBits", D("<block name=\"a\" type=\"ADC\"><param name=\"bits\" value=\"40\"/></block>"),
     RUN, 2, AT2, "bits is 40, outside its range [2, 32]"},
    {"AdcRange", D("<block name=\"a\" type=\"ADC\"><param name=\"range\" value=\"0\"/></block>"),
     RUN, 2, AT2, "range is 0, outside its range (0, inf)"},
    {"DacLimit", D("<block name=\"a\" type=\"DAC\"><param name=\"limit\" value=\"1e6\"/></block>"),
     RUN, 2, AT2, "limit is a whole number of counts from 1 to 32768"},
    {"DecimateRcgAtTheWrongRate",
     D("<block name=\"d\" type=\"Decimate\"><param name=\"factor\" value=\"4\"/></block>"), RUN, 2,
     AT2, "designed at 65536 Hz"},
    {"DecimateBadFilter",
     D("<block name=\"d\" type=\"Decimate\"><param name=\"factor\" value=\"4\"/>"
       "<param name=\"filter\" value=\"fir\"/></block>"),
     RUN, 2, AT2, "filter must be \"rcg\" or \"none\", not \"fir\""},
    {"UpsampleReadsTheWrongRate",
     D("<block name=\"s\" type=\"Sine\" rate=\"512\"><param name=\"frequency\" "
       "value=\"1\"/></block>\n"
       "<block name=\"u\" type=\"Upsample\"><param name=\"factor\" value=\"4\"/>"
       "<param name=\"filter\" value=\"none\"/></block>\n"
       "<connect from=\"s.out\" to=\"u.in\"/>"),
     RUN, 2, "$D/d.xml:3: error: ", "it reads a signal at 256 Hz, but 's' runs at 512 Hz"},
    {"EventUnknownParameter",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>\n"
       "<event time=\"0.05\" set=\"g.q=2\"/>"),
     RUN, 2, "$D/d.xml:3: error: ", "event g.q=2: 'Gain' has no parameter 'q'"},
    {"EventOutsideTheRun",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>\n"
       "<event time=\"0.5\" set=\"g.k=2\"/>"),
     RUN, 2, "$D/d.xml:3: error: ", "outside the run (0 to 0.1 s)"},
    {"EventNegativeTime",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>\n"
       "<event time=\"-1\" set=\"g.k=2\"/>"),
     RUN, 2, "$D/d.xml:3: error: ", "outside the run"},
    {"EventChangesStructure",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" "
       "value=\"zpk([],[1],1)\"/></block>\n"
       "<event time=\"0.05\" set=\"f.design=zpk([],[1;2;3],1)\"/>"),
     RUN, 2, "$D/d.xml:3: error: ", "changes the structure of 'f'"},
    {"EventOnTheRunsRate",
     "<diagram name=\"d\" rate=\"fs\" duration=\"0.1\">\n<param name=\"fs\" value=\"1024\"/>\n"
     "<block name=\"c\" type=\"Constant\"/><block name=\"i\" type=\"Integrator\"/>"
     "<connect from=\"c.out\" to=\"i.in\"/>\n<event time=\"0.05\" set=\"fs=2048\"/>\n</diagram>\n",
     RUN, 2, "$D/d.xml:4: error: ", "event fs=2048 changes the run's rate or duration"},
    {"EventOnABlocksRate",
     D("<param name=\"r\" value=\"512\"/>\n<block name=\"s\" type=\"Sine\" rate=\"r\">"
       "<param name=\"frequency\" value=\"1\"/></block>\n<event time=\"0.05\" set=\"r=256\"/>"),
     RUN, 2, "$D/d.xml:4: error: ", "event r=256 changes the rate of 's'"},
    {"EventAfterTheLastStep",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>\n"
       "<event time=\"0.0999\" set=\"g.k=2\"/>"),
     RUN, 2, "$D/d.xml:3: error: ", "after the run's last step (t = 0.0986328 s)"},
    {"SeedPastTwoToThe64",
     D("<block name=\"w\" type=\"WhiteNoise\"/><probe name=\"w\" signal=\"w.out\"/>"),
     RUN " --seed 18446744073709551616", 2, CMD,
     "--seed: must be a whole number from 0 to 18446744073709551615"},
    {"EventCommandLineMalformed",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"),
     RUN " --event 0.05", 2, CMD, "--event: an event is T:NAME=VALUE"},
    {"WhiteNoiseNegativeSigma",
     D("<block name=\"w\" type=\"WhiteNoise\"><param name=\"sigma\" "
       "value=\"-1\"/></block>"),
     RUN, 2, AT2, "sigma is -1, outside its range [0, inf)"},
    {"WhiteNoiseNegativeSeed",
     D("<block name=\"w\" type=\"WhiteNoise\"><param name=\"seed\" "
       "value=\"-1\"/></block>"),
     RUN, 2, AT2, "seed is -1, outside its range [0, inf)"},
    {"StateSpaceNotSquare",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"A\" value=\"1 2\"/>"
       "<param name=\"B\" value=\"1\"/><param name=\"C\" value=\"1\"/></block>"),
     RUN, 2, AT2, "A must be square"},
    {"StateSpaceBRows",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"A\" value=\"0 1; -1 0\"/>"
       "<param name=\"B\" value=\"1\"/><param name=\"C\" value=\"1 0\"/></block>"),
     RUN, 2, AT2, "B has 1 rows; it needs one per state, 2"},
    {"StateSpaceDShape",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"A\" value=\"-1\"/>"
       "<param name=\"B\" value=\"1\"/><param name=\"C\" value=\"1\"/>"
       "<param name=\"D\" value=\"1 2\"/></block>"),
     RUN, 2, AT2, "D is 1×2"},
    {"StateSpaceNoInputs",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"A\" value=\"-1\"/>"
       "<param name=\"C\" value=\"1\"/></block>"),
     RUN, 2, AT2, "no inputs"},
    {"StateSpaceDomain",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"D\" value=\"1\"/>"
       "<param name=\"domain\" value=\"z\"/></block>"),
     RUN, 2, AT2, "domain must be \"continuous\" or \"discrete\", not \"z\""},
    {"StateSpaceX0Count",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"A\" value=\"-1\"/>"
       "<param name=\"B\" value=\"1\"/><param name=\"C\" value=\"1\"/>"
       "<param name=\"x0\" value=\"1 2\"/></block>"),
     RUN, 2, AT2, "x0 has 2 values; the system has 1 states"},
    {"StateSpaceFileNotJson",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"file\" value=\"ss_bad.json\"/>"
       "</block>"),
     RUN, 2, AT2, "ss_bad.json:4: not JSON"},
    {"StateSpaceFileRate",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"file\" value=\"ss_rate.json\"/>"
       "</block>"),
     RUN, 2, AT2, "at 2048 Hz; this block runs at 1024 Hz"},
    {"StateSpaceFileRagged",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"file\" "
       "value=\"ss_ragged.json\"/></block>"),
     RUN, 2, AT2, "row 2 of \"A\" is not a list of 2 numbers"},
    {"StateSpaceFileAndMatrices",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"file\" value=\"ss_rate.json\"/>"
       "<param name=\"D\" value=\"1\"/></block>"),
     RUN, 2, AT2, "give file or D, not both"},
    {"StateSpaceFileMissing",
     D("<block name=\"s\" type=\"StateSpace\"><param name=\"file\" value=\"nope.json\"/>"
       "</block>"),
     RUN, 2, AT2, "not found"},
    {"GroupSingularLoop",
     D("<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" value=\"SOS\"/></block>"
       "<block name=\"s\" type=\"Sum\"/><block name=\"k\" type=\"Gain\"><param name=\"k\" "
       "value=\"1\"/></block><connect from=\"m.x\" to=\"s.in1\"/><connect from=\"s.out\" "
       "to=\"k.in\"/><connect from=\"k.out\" to=\"s.in2\"/><connect from=\"s.out\" "
       "to=\"m.F_x\"/>"),
     RUN, 2, AT2, "the continuous group of m, s, k: the couplings inside it are a singular"},
    {"GroupNonlinearLoop",
     D("<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" value=\"SOS\"/></block>"
       "<block name=\"s\" type=\"Sum\"/><block name=\"c\" type=\"Saturation\"><param "
       "name=\"limit\" value=\"1\"/></block><connect from=\"m.x\" to=\"s.in1\"/><connect "
       "from=\"s.out\" to=\"c.in\"/><connect from=\"c.out\" to=\"s.in2\"/><connect "
       "from=\"s.out\" to=\"m.F_x\"/>"),
     RUN, 2, AT2, "algebraic loop: s.out → c.in, c.out → s.in2"},
    {"TransferFunctionImproper",
     D("<block name=\"t\" type=\"TransferFunction\"><param name=\"num\" value=\"1 0 0\"/>"
       "<param name=\"den\" value=\"1 1\"/></block>"),
     RUN, 2, AT2, "improper"},
    {"TransferFunctionBoth",
     D("<block name=\"t\" type=\"TransferFunction\"><param name=\"den\" value=\"1 1\"/>"
       "<param name=\"poles\" value=\"-1\"/></block>"),
     RUN, 2, AT2, "not both"},
    {"TransferFunctionZeroDen",
     D("<block name=\"t\" type=\"TransferFunction\"><param name=\"den\" value=\"0 0\"/>"
       "</block>"),
     RUN, 2, AT2, "den must not be zero"},
    {"TransferFunctionLoneComplexPole",
     D("<block name=\"t\" type=\"TransferFunction\"><param name=\"poles\" "
       "value=\"-1+2i\"/></block>"),
     RUN, 2, AT2, "conjugates"},
    {"RigidBodyNegativeLoad",
     D("<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" value=\"SOS\"/>"
       "<param name=\"m_load\" value=\"-1\"/></block>"),
     RUN, 2, AT2, "m_load is -1, outside its range [0, inf)"},
    {"DiagramIntegrator",
     "<diagram name=\"d\" rate=\"1024\" duration=\"0.1\" integrator=\"euler\">\n"
     "<block name=\"c\" type=\"Constant\"/>\n</diagram>\n",
     RUN, 2, "$D/d.xml:1: error: ", "integrator=\"euler\" is not one there is"},
    {"DiagramSubsteps",
     "<diagram name=\"d\" rate=\"1024\" duration=\"0.1\" substeps=\"2.5\">\n"
     "<block name=\"c\" type=\"Constant\"/>\n</diagram>\n",
     RUN, 2, "$D/d.xml:1: error: ", "substeps must be a whole number"},
    {"IntegratorMethod",
     D("<block name=\"i\" type=\"Integrator\"><param name=\"method\" "
       "value=\"rk4\"/></block>"),
     RUN, 2, AT2, "method must be"},
    {"IntegratorNegativeLimit",
     D("<block name=\"i\" type=\"Integrator\"><param name=\"limit\" "
       "value=\"-1\"/></block>"),
     RUN, 2, AT2, "limit is -1, outside its range [0, inf)"},
    {"FilterBankNegativeLimit",
     D("<block name=\"f\" type=\"FilterBank\"><param name=\"limit\" "
       "value=\"-1\"/></block>"),
     RUN, 2, AT2, "limit is -1, outside its range [0, inf)"},
    {"FilterNothing", D("<block name=\"f\" type=\"Filter\"/>"), RUN, 2, AT2,
     "needs zeros/poles, sos, design or foton"},
    {"FilterTwoWays",
     D("<block name=\"f\" type=\"Filter\"><param name=\"poles\" value=\"1\"/>"
       "<param name=\"sos\" value=\"1 0 0 1 0 0\"/></block>"),
     RUN, 2, AT2, "not several"},
    {"FilterSosShort",
     D("<block name=\"f\" type=\"Filter\"><param name=\"sos\" value=\"1 0 0\"/>"
       "</block>"),
     RUN, 2, AT2, "6 numbers"},
    {"FilterPrewarpAboveNyquist",
     D("<block name=\"f\" type=\"Filter\"><param name=\"poles\" "
       "value=\"1\"/><param name=\"prewarp\" value=\"600\"/></block>"),
     RUN, 2, AT2, "prewarp must be"},
    {"FilterUnknownPlane",
     D("<block name=\"f\" type=\"Filter\"><param name=\"poles\" value=\"1\"/>"
       "<param name=\"plane\" value=\"q\"/></block>"),
     RUN, 2, AT2, "plane"},
    {"FotonNoModule",
     D("<block name=\"f\" type=\"FilterBank\"><param name=\"foton\" "
       "value=\"foton.txt\"/><param name=\"sections\" value=\"1\"/></block>"),
     RUN, 2, AT2, "module="},
    {"FotonSectionOutOfRange",
     D("<block name=\"f\" type=\"FilterBank\"><param name=\"foton\" value=\"foton.txt\"/>"
       "<param name=\"module\" value=\"M\"/><param name=\"sections\" value=\"11\"/></block>"),
     RUN, 2, AT2, "outside 1–10"},
    {"FotonSwitchingTypeHuge",
     D("<block name=\"f\" type=\"FilterBank\"><param name=\"foton\" value=\"foton_type.txt\"/>"
       "<param name=\"module\" value=\"M\"/><param name=\"sections\" value=\"1\"/></block>"),
     RUN, 2, "$D/foton_type.txt:3: error: ", "from 0 to 99"},
    {"FotonTimeoutHuge",
     D("<block name=\"f\" type=\"FilterBank\"><param name=\"foton\" "
       "value=\"foton_timeout.txt\"/><param name=\"module\" value=\"M\"/>"
       "<param name=\"sections\" value=\"1\"/></block>"),
     RUN, 2, "$D/foton_timeout.txt:3: error: ", "from 0 to 1e9"},
    {"DesignPolynomialDegree",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" value=\"rpoly([1],[1 2 3 4 5 "
       "6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 "
       "37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 "
       "66],1)\"/></block>"),
     "check $D/d.xml", 2, AT2, "a polynomial of degree 65: at most 64"},
    {"FotonSectionNotANumber",
     D("<block name=\"f\" type=\"FilterBank\"><param name=\"foton\" value=\"foton.txt\"/>"
       "<param name=\"module\" value=\"M\"/><param name=\"sections\" value=\"one\"/></block>"),
     RUN, 2, AT2, "not a section number"},
    {"FotonIsAFolder",
     D("<block name=\"f\" type=\"FilterBank\"><param name=\"foton\" "
       "value=\"folder\"/><param name=\"module\" value=\"M\"/></block>"),
     RUN, 2, AT2, "not found"},
    {"RigidBodyZeroGravity",
     D("<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" "
       "value=\"SOS\"/><param name=\"g\" value=\"0\"/></block>"),
     RUN, 2, AT2, "g is 0, outside its range (0, inf)"},
    {"RigidBodyNegativeDamping",
     D("<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" "
       "value=\"SOS\"/><param name=\"gamma_x\" value=\"-1\"/></block>"),
     RUN, 2, AT2, "gamma_x is -1, outside its range [0, inf)"},
    {"RigidBodyZeroInertia",
     D("<block name=\"m\" type=\"RigidBody\"><param name=\"preset\" "
       "value=\"SOS\"/><param name=\"I_yaw\" value=\"0\"/></block>"),
     RUN, 2, AT2, "I_yaw is 0, outside its range (0, inf)"},
    {"SeismicNothing", D("<block name=\"g\" type=\"SeismicNoise\"/>"), RUN, 2, AT2, "give asd="},
    {"SeismicBadPoint",
     D("<block name=\"g\" type=\"SeismicNoise\"><param name=\"asd\" "
       "value=\"1-1e-6\"/></block>"),
     RUN, 2, AT2, "is not a point f:asd"},
    {"SeismicNegativeScale",
     D("<block name=\"g\" type=\"SeismicNoise\"><param name=\"model\" "
       "value=\"NLNM\"/><param name=\"scale\" value=\"-2\"/></block>"),
     RUN, 2, AT2, "scale is -2, outside its range (0, inf)"},
    {"SeismicFminTooHigh",
     D("<block name=\"g\" type=\"SeismicNoise\"><param name=\"model\" "
       "value=\"NLNM\"/><param name=\"fmin\" value=\"500\"/></block>"),
     RUN, 2, AT2, "fmin must lie below rate/8 (128 Hz)"},
    {"SeismicNegativeAsdInFile",
     D("<block name=\"g\" type=\"SeismicNoise\"><param "
       "name=\"asd_file\" value=\"asd_neg.csv\"/></block>"),
     RUN, 2, AT2, "asd_neg.csv"},
    {"FileSourceNaN",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"nan.csv\"/><param name=\"column\" value=\"a\"/></block>"),
     RUN, 2, "$D/nan.csv:3: error: ", "not a finite number"},
    {"FileSourceInf",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"inf.csv\"/><param name=\"column\" value=\"a\"/></block>"),
     RUN, 2, "$D/inf.csv:3: error: ", "not a finite number"},
    {"FileSourceEmptyField",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"empty_field.csv\"/><param name=\"column\" value=\"a\"/>"
       "</block>"),
     RUN, 2, "$D/empty_field.csv:3: error: ", "empty field"},
    {"FileSourceRagged",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"ragged.csv\"/><param name=\"column\" value=\"a\"/></block>"),
     RUN, 2, "$D/ragged.csv:3: error: ", "3 fields where the header has 2"},
    {"FileSourceOverflow",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"huge.csv\"/><param name=\"column\" value=\"a\"/></block>"),
     RUN, 2, "$D/huge.csv:2: error: ", "not a finite number"},
    {"FileSourceBlank",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"blank.csv\"/><param name=\"column\" value=\"a\"/></block>"),
     RUN, 2, "$D/blank.csv:", "empty CSV file"},
    {"FileSourceFolder",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"folder\"/><param name=\"column\" value=\"a\"/></block>"),
     RUN, 2, AT2, "not found"},
    {"FileSourceColumnZero",
     D("<block name=\"f\" type=\"FileSource\"><param name=\"file\" "
       "value=\"data.csv\"/><param name=\"column\" value=\"0\"/></block>"),
     RUN, 2, AT2, "has no column '0'"},
    // Command line
    {"UnknownCommand", nullptr, "frobnicate", 2, CMD, "unknown command 'frobnicate'"},
    {"MisspelledCommand", nullptr, "rn $D/d.xml", 2, CMD, "did you mean 'run'"},
    {"NoCommand", nullptr, "", 2, CMD, "subcommand is required"},
    {"UnknownOption", D(C1), RUN " --bogus", 2, CMD, "--bogus"},
    {"MissingDiagram", nullptr, "run $D/missing.xml", 2, CMD,
     "cannot read '$D/missing.xml': No such file or directory"},
    {"DiagramIsAFolder", nullptr, "run $D/folder", 2, CMD, "it is a folder"},
    {"SetWithoutValue", D(C1), RUN " --set c.value", 2, CMD, "--set needs NAME=VALUE"},
    {"SetUnknownDiagramParam", D(C1), RUN " --set g=1", 2, CMD "--set g: ", "no parameter 'g'"},
    {"SetUnknownBlockParam", D(C1), RUN " --set c.kk=1", 2,
     CMD "--set c.kk: ", "'Constant' has no parameter 'kk'"},
    {"SetBadExpression", D(C1), RUN " --set c.value=1+", 2,
     CMD "--set c.value: ", "bad expression"},
    {"SetUndefinedName", D(C1), RUN " --set c.value=zz", 2,
     CMD "--set c.value: ", "undefined name 'zz'"},
    {"OutputIsAFolder", D(C1), "run $D/d.xml -o $D/folder", 2, CMD "--output: ", "is a folder"},
    {"OutputFolderMissing", D(C1), "run $D/d.xml -o $D/none/out.csv", 2,
     CMD "--output: ", "there is no folder"},
    {"SeedNotANumber", D(C1), RUN " --seed x", 2, CMD, "--seed"},
    {"SeedNegative", D(C1), RUN " --seed -1", 2, CMD, "--seed"},
    {"ListUnknownType", nullptr, "list Gian", 2, CMD, "did you mean 'Gain'"},
    {"TfNoInput", D(C1), "tf $D/d.xml --out c.out", 2, CMD, "tf needs --in"},
    {"TfInfiniteFmax", D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"),
     "tf $D/d.xml --in g.in --out g.out --fmax inf", 2, CMD, "must be positive"},
    {"TfTooManyPoints",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"),
     "tf $D/d.xml --in g.in --out g.out --points 1e9", 2, CMD, "--points"},
    {"TfMeasureZeroAmplitude",
     D("<block name=\"g\" type=\"Gain\"><param name=\"k\" value=\"1\"/></block>"),
     "tf $D/d.xml --in g.in --out g.out --measure --amplitude 0", 2, CMD, "--amplitude"},
    {"ModesMissingDiagram", nullptr, "modes $D/missing.xml", 2, CMD, "cannot read"},
    {"AsdNegativeSegment", nullptr, "asd $D/run.csv --segment -4", 2,
     CMD "--segment: ", "positive"},
    {"AsdBadOverlap", nullptr, "asd $D/run.csv --overlap 1", 2, CMD "--overlap: ", "below 1"},
    {"AsdUnknownWindow", nullptr, "asd $D/run.csv --window hanning", 2,
     CMD "--window: ", "unknown window"},
    {"AsdNotARun", nullptr, "asd $D/f.csv", 2, "$D/f.csv:1: error: ", "starts with the column t"},
    {"AsdTooShort", nullptr, "asd $D/headeronly.csv", 2,
     "$D/headeronly.csv:1: error: ", "fewer than 8 rows"},
    {"AsdUneven", nullptr, "asd $D/uneven.csv", 2, "$D/uneven.csv:", "not evenly spaced"},
    {"AsdMissingFile", nullptr, "asd $D/none.csv", 2, CMD, "cannot read '$D/none.csv'"},
    {"PlotNoOutput", nullptr, "plot $D/run.csv", 2, CMD, "--output"},
    {"PlotMixedKinds", nullptr, "plot $D/run.csv $D/f.csv -o $D/out.png", 2,
     "$D/f.csv:1: error: ", "different kinds"},
    {"PlotOutputFolder", nullptr, "plot $D/run.csv -o $D/folder", 2,
     CMD "--output: ", "is a folder"},
    {"CheckBinary", nullptr, "check $D/bin.xml", 2, "$D/bin.xml:1: error: ", "XML"},
    // Runtime faults
    {"BlowUpNamedAtItsStep",
     D("<block name=\"c\" type=\"Constant\"/><block name=\"sum\" type=\"Sum\"/>"
       "<block name=\"z\" type=\"Delay\"/><block name=\"g\" type=\"Gain\"><param name=\"k\" "
       "value=\"1e200\"/></block><connect from=\"c.out\" to=\"sum.in1\"/>"
       "<connect from=\"g.out\" to=\"sum.in2\"/><connect from=\"sum.out\" to=\"z.in\"/>"
       "<connect from=\"z.out\" to=\"g.in\"/><probe name=\"z\" signal=\"z.out\"/>"),
     RUN, 1, CMD, "signal sum.out became infinite at t = 0.00195312 s (step 2)"},
    {"NaNFromTheInputs",
     D("<block name=\"s\" type=\"Sine\"><param name=\"frequency\" value=\"1\"/></block>"
       "<block name=\"p\" type=\"Product\"/><block name=\"big\" type=\"Constant\">"
       "<param name=\"value\" value=\"1e308\"/></block>"
       "<block name=\"q\" type=\"Product\"/><connect from=\"big.out\" to=\"p.in1\"/>"
       "<connect from=\"big.out\" to=\"p.in2\"/><connect from=\"p.out\" to=\"q.in1\"/>"
       "<connect from=\"s.out\" to=\"q.in2\"/><probe name=\"s\" signal=\"s.out\"/>"),
     RUN, 1, CMD, "signal p.out became infinite at t = 0 s (step 0)"},
    {"StateBlowsUpUnprobed",
     D("<block name=\"i\" type=\"Integrator\"/><block name=\"c\" type=\"Constant\">"
       "<param name=\"value\" value=\"1e308\"/></block><connect from=\"c.out\" to=\"i.in\"/>"
       "<block name=\"k\" type=\"Constant\"/><probe name=\"k\" signal=\"k.out\"/>"
       "<block name=\"j\" type=\"Integrator\"/><connect from=\"i.out\" to=\"j.in\"/>"),
     "run $D/d.xml -o $D/out.csv --duration 2 --rate 8", 1, CMD, "became"},
    // Probes of states, ports and wildcards; the command line's --probe
    {"ProbeStateMissing", D("<block name=\"i\" type=\"Integrator\"/><probe signal=\"i.xx\"/>"), RUN,
     2, AT2, "probe of a missing signal 'i.xx' (did you mean 'i.x'?)"},
    {"ProbeWildcardMatchesNothing", D(C1 "<probe signal=\"z*.out\"/>"), RUN, 2, AT2,
     "matches no signal, port or state"},
    {"ProbeWildcardWithName", D(C1 "<probe name=\"n\" signal=\"c.*\"/>"), RUN, 2, AT2,
     "drop name="},
    {"ProbeWildcardDuplicates", D(C1 "<probe signal=\"c.*\"/><probe signal=\"c.out\"/>"), RUN, 2,
     AT2, "duplicate probe name 'c.out'"},
    {"CommandLineProbeMissing", D(C1), "run $D/d.xml -o $D/out.csv --probe c.in", 2,
     CMD "--probe c.in: ", "missing signal"},
    {"CommandLineProbeTwice", D(C1), "run $D/d.xml -o $D/out.csv --probe c.out --probe c.out", 2,
     CMD "--probe c.out: ", "already has a probe 'c.out'"},
    // HDF5
    {"Hdf5ToStandardOutput", D(C1), "run $D/d.xml -o /dev/stdout.h5", 2,
     CMD "--output: ", "is not a regular file"},
    {"Hdf5IntoAFolderThatIsNot", D(C1), "run $D/d.xml -o $D/none/out.h5", 2,
     CMD "--output: ", "there is no folder"},
    {"FileSourceNotHdf5Dataset",
     D("<block name=\"s\" type=\"FileSource\"><param name=\"file\" value=\"ss.h5\"/>"
       "<param name=\"column\" value=\"E\"/></block>"),
     "run $D/d.xml -o $D/out.csv", 2, AT2, "has no dataset 'E' (it has: A, B, C, D"},
    {"FileSourceHdf5Matrix",
     D("<block name=\"s\" type=\"FileSource\"><param name=\"file\" value=\"ss.h5\"/>"
       "<param name=\"column\" value=\"A\"/></block>"),
     "run $D/d.xml -o $D/out.csv", 2, AT2, "is not a one-dimensional series"},
    // linearize, draw, modes
    {"LinearizeInputIsAnOutput", D(C1), "linearize $D/d.xml --in c.out -o $D/out.csv", 2,
     CMD "--in: ", "'c.out' is an output"},
    {"LinearizeOutputMissing", D(C1), "linearize $D/d.xml --out c.oot -o $D/out.csv", 2,
     CMD "--out: ", "no output port 'c.oot' (did you mean 'c.out'?)"},
    {"DrawUnknownFormat", D(C1), "draw $D/d.xml -o $D/out.jpg", 2,
     CMD "--output: ", "the picture is .svg, .png or .pdf"},
    {"DrawNegativeDepth", D(C1), "draw $D/d.xml --depth -3 -o $D/out.dot", 2, CMD,
     "--depth must be 0 or more"},
    {"DesignNameUnknown",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" "
       "value=\"notch(f_line,30,40)\"/></block>"),
     "check $D/d.xml", 2, AT2, "undefined name 'f_line'"},
    {"DesignComb",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" "
       "value=\"comb(60,30,40,3)\"/></block>"),
     "check $D/d.xml", 2, AT2, "comb is read with amp < 0 only"},
    {"DesignExtraArgument",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" "
       "value=\"notch(60,30,40,2)\"/></block>"),
     "check $D/d.xml", 2, AT2, "too many arguments: notch(f, Q, depth) takes at most 3"},
    {"DesignGainFormat",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" "
       "value=\"gain(6,&quot;decibel&quot;)\"/></block>"),
     "check $D/d.xml", 2, AT2, "the gain's format is \"dB\" or \"scalar\""},
    {"DesignNotchShallow",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" "
       "value=\"notch(60,30,2)\"/></block>"),
     "check $D/d.xml", 2, AT2, "above 3.01 dB"},
    {"FabryPerotTransmissivityZero",
     D("<block name=\"c\" type=\"FabryPerot\"><param name=\"length\" value=\"4000\"/>"
       "<param name=\"T_in\" value=\"0\"/><param name=\"T_end\" value=\"1e-5\"/></block>"),
     "check $D/d.xml", 2, AT2, "T_in is 0, outside its range (0, 1)"},
    {"FabryPerotTransmissivityOne",
     D("<block name=\"c\" type=\"FabryPerot\"><param name=\"length\" value=\"4000\"/>"
       "<param name=\"T_in\" value=\"0.01\"/><param name=\"T_end\" value=\"1\"/></block>"),
     "check $D/d.xml", 2, AT2, "T_end is 1, outside its range (0, 1)"},
    {"FabryPerotLossTooLarge",
     D("<block name=\"c\" type=\"FabryPerot\"><param name=\"length\" value=\"4000\"/>"
       "<param name=\"T_in\" value=\"0.6\"/><param name=\"loss_in\" value=\"0.5\"/>"
       "<param name=\"T_end\" value=\"1e-5\"/></block>"),
     "check $D/d.xml", 2, AT2, "T_in + loss_in must be below 1"},
    {"FabryPerotLengthZero",
     D("<block name=\"c\" type=\"FabryPerot\"><param name=\"length\" value=\"0\"/>"
       "<param name=\"T_in\" value=\"0.01\"/><param name=\"T_end\" value=\"1e-5\"/></block>"),
     "check $D/d.xml", 2, AT2, "length is 0, outside its range (0, inf)"},
    {"FabryPerotNegativeFmod",
     D("<block name=\"c\" type=\"FabryPerot\"><param name=\"length\" value=\"4000\"/>"
       "<param name=\"T_in\" value=\"0.01\"/><param name=\"T_end\" value=\"1e-5\"/>"
       "<param name=\"f_mod\" value=\"-9e6\"/></block>"),
     "check $D/d.xml", 2, AT2, "f_mod is -9000000, outside its range [0, inf)"},
    {"FabryPerotOrderSix",
     D("<block name=\"c\" type=\"FabryPerot\"><param name=\"length\" value=\"4000\"/>"
       "<param name=\"T_in\" value=\"0.01\"/><param name=\"T_end\" value=\"1e-5\"/>"
       "<param name=\"order\" value=\"6\"/></block>"),
     "check $D/d.xml", 2, AT2, "order is 6, outside its range [1, 5]"},
    {"FabryPerotOrderZero",
     D("<block name=\"c\" type=\"FabryPerot\"><param name=\"length\" value=\"4000\"/>"
       "<param name=\"T_in\" value=\"0.01\"/><param name=\"T_end\" value=\"1e-5\"/>"
       "<param name=\"order\" value=\"0\"/></block>"),
     "check $D/d.xml", 2, AT2, "order is 0, outside its range [1, 5]"},
    {"PlotXrangeBackwards", nullptr, "plot $D/data.csv -o $D/p.png --xrange 5:1", 2, CMD,
     "--xrange must be A:B"},
    {"PlotXrangeWord", nullptr, "plot $D/data.csv -o $D/p.png --xrange 0:x", 2, CMD, "not '0:x'"},
    {"ThresholdOffAboveOn",
     D("<block name=\"t\" type=\"Threshold\"><param name=\"on\" value=\"1\"/>"
       "<param name=\"off\" value=\"2\"/></block>"),
     "check $D/d.xml", 2, AT2, "off = 2 lies above on = 1"},
    {"ThresholdNoLevel", D("<block name=\"t\" type=\"Threshold\"/>"), "check $D/d.xml", 2, AT2,
     "needs parameter 'on'"},
    {"ThresholdInitialWord",
     D("<block name=\"t\" type=\"Threshold\"><param name=\"on\" value=\"1\"/>"
       "<param name=\"initial\" value=\"on\"/></block>"),
     "check $D/d.xml", 2, AT2, "initial must be \"low\" or \"high\""},
    {"SwitchThresholdNaN",
     D("<block name=\"s\" type=\"Switch\"><param name=\"threshold\" value=\"0/0\"/>"
       "</block>"),
     "check $D/d.xml", 2, AT2, "expression '0/0' is not a finite number"},
    {"SaturationNoRange", D("<block name=\"s\" type=\"Saturation\"/>"), "check $D/d.xml", 2, AT2,
     "give the range"},
    {"SaturationLimitAndUpper",
     D("<block name=\"s\" type=\"Saturation\"><param name=\"limit\" value=\"1\"/>"
       "<param name=\"upper\" value=\"2\"/></block>"),
     "check $D/d.xml", 2, AT2, "not both"},
    {"SaturationEmptyRange",
     D("<block name=\"s\" type=\"Saturation\"><param name=\"lower\" value=\"1\"/>"
       "<param name=\"upper\" value=\"1\"/></block>"),
     "check $D/d.xml", 2, AT2, "upper = 1 must lie above lower = 1"},
    {"SaturationNegativeLimit",
     D("<block name=\"s\" type=\"Saturation\"><param name=\"limit\" value=\"-3\"/>"
       "</block>"),
     "check $D/d.xml", 2, AT2, "limit is -3, outside its range (0, inf)"},
    {"DesignBandPassEdges",
     D("<block name=\"f\" type=\"Filter\"><param name=\"design\" "
       "value=\"butter(&quot;BandPass&quot;,2,20,10)\"/></block>"),
     "check $D/d.xml", 2, AT2, "the upper edge must be above the lower one"},
};

#undef D
#undef C1
#undef RUN
#undef AT2
#undef CMD

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class Catalogue : public ::testing::TestWithParam<Case> {};

TEST_P(Catalogue, OneMessageWhereTheMistakeIsTheRightStatusAndNoOutput) {
  const Case& c = GetParam();
  const std::string dir = TempDir();
  WriteFiles(dir);
  if (c.diagram) std::ofstream(dir + "/d.xml") << c.diagram;
  std::set<std::string> before;
  for (const auto& e : fs::directory_iterator(dir)) before.insert(e.path().filename().string());
  const CliResult r = RunCli(Replace(c.args, dir));
  EXPECT_EQ(r.status, c.status) << r.err;
  // Exactly one error line; any other line is a warning.
  std::istringstream lines(r.err);
  int errors = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.find(": error: ") != std::string::npos) {
      ++errors;
      EXPECT_EQ(line.rfind(Replace(c.where, dir), 0), 0u)
          << line << "\n(expected to start with " << Replace(c.where, dir) << ")";
      EXPECT_NE(line.find(Replace(c.says, dir)), std::string::npos)
          << line << "\n(expected " << c.says << ")";
      for (char ch : line) EXPECT_TRUE(static_cast<unsigned char>(ch) >= 0x20) << line;
    } else {
      EXPECT_NE(line.find(": warning: "), std::string::npos) << "not a warning: " << line;
    }
  }
  EXPECT_EQ(errors, 1) << r.err;
  // Nothing new in the folder: no output, no temporary file.
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_TRUE(before.count(e.path().filename().string())) << "left behind: " << e.path();
}

INSTANTIATE_TEST_SUITE_P(Trust, Catalogue, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Trust, TheCatalogueHasMoreThan150CasesWithTheFirstPart) {
  // This file's cases, BadInputTest.cc's and the analysis commands' ones.
  EXPECT_GE(std::size(kCases) + 47 + 12, 150u);
}

// A nested parameter given by name is the enclosing box's value, evaluated
// where that box's value was written: 2.5, not the inner box's own g = 10
// times 5.
TEST(Trust, AUseSiteNameIsReadInTheEnclosingScope) {
  const std::string path = WriteTemp("nested.xml", R"(<diagram name="n" rate="10" duration="0.1">
  <param name="g" value="5"/>
  <box name="Inner">
    <param name="g" value="10"/>
    <param name="g_x" value="1"/>
    <block name="k" type="Constant"><param name="value" value="g_x/2"/></block>
    <output name="out"/><connect from="k.out" to="out"/>
  </box>
  <box name="Outer">
    <param name="gx" value="g"/>
    <block name="in" type="Inner"><param name="g_x" value="gx"/></block>
    <output name="out"/><connect from="in.out" to="out"/>
  </box>
  <block name="o" type="Outer"/>
  <probe name="v" signal="o.out"/>
</diagram>)");
  Model m = LoadModel(path, StandardPrimitives());
  EXPECT_EQ(RunProbes(m)["v"][0], 2.5);
  // A text (a preset) passed through two boxes by name is read where it was written.
  const std::string text = WriteTemp("text.xml", R"(<diagram name="n" rate="10" duration="0.1">
  <param name="p" value="LOS"/>
  <box name="M"><param name="p" value="SOS"/><param name="which" value="SOS"/>
    <block name="m" type="RigidBody"><param name="preset" value="which"/></block>
    <output name="x"/><connect from="m.x" to="x"/></box>
  <box name="N"><param name="q" value="p"/>
    <block name="m" type="M"><param name="which" value="q"/></block></box>
  <block name="n" type="N"/>
</diagram>)");
  Model t = LoadModel(text, StandardPrimitives());
  EXPECT_NE(t.blocks[0].block->Describe().find("I_pitch 0.0"), std::string::npos)
      << t.blocks[0].block->Describe();  // LOS: I ≈ 0.05 kg·m²; SOS would be 3e-5
}

// SIGINT and SIGTERM end a run cleanly: the status says which, and nothing is
// left; with --keep-partial the rows so far are kept, complete, and marked.
// Whether a run in `dir` is writing: a file other than the diagram and the
// kept partial runs, not empty.
bool Writing(const std::string& dir) {
  std::error_code error;
  for (const auto& e : fs::directory_iterator(dir, error)) {
    const std::string name = e.path().filename().string();
    if (name == "long.xml" || name.find(".partial") != std::string::npos) continue;
    if (fs::file_size(e.path(), error) > 0 && !error) return true;
  }
  return false;
}

TEST(Trust, SignalsEndARunCleanly) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/long.xml") << R"(<diagram name="l" rate="16384" duration="100000">
  <block name="s" type="Sine"><param name="frequency" value="3"/></block>
  <probe name="s" signal="s.out"/></diagram>)";
  for (const int signo : {SIGINT, SIGTERM, SIGHUP}) {
    for (const bool keep : {false, true}) {
      const std::string out = dir + "/out" + std::to_string(signo) + (keep ? "k" : "") + ".csv";
      const pid_t pid = fork();
      if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        dup2(null, 2);
        execl(E2ESIM_EXE, E2ESIM_EXE, "run", (dir + "/long.xml").c_str(), "-o", out.c_str(),
              keep ? "--keep-partial" : "--quiet", static_cast<char*>(nullptr));
        _exit(99);
      }
      // Signalled once the run is writing its rows (a fixed wait could come,
      // on a loaded machine, before the run has set its handlers).
      for (int wait = 0; wait < 6000 && !Writing(dir); ++wait) usleep(10000);
      usleep(100000);
      kill(pid, signo);
      int status = 0;
      waitpid(pid, &status, 0);
      ASSERT_TRUE(WIFEXITED(status)) << signo;
      EXPECT_EQ(WEXITSTATUS(status), 128 + signo);
      EXPECT_FALSE(fs::exists(out));
      if (!keep) {
        EXPECT_FALSE(fs::exists(out + ".partial"));
        continue;
      }
      ASSERT_TRUE(fs::exists(out + ".partial"));
      std::ifstream in(out + ".partial");
      std::string line, last, previous;
      long rows = 0;
      while (std::getline(in, line)) {
        previous = last;
        last = line;
        ++rows;
      }
      EXPECT_GT(rows, 100);
      EXPECT_EQ(last.rfind("# e2esim: partial run: stopped by SIG", 0), 0u) << last;
      // The last data row is whole: two fields, the second a number.
      EXPECT_EQ(std::count(previous.begin(), previous.end(), ','), 1) << previous;
    }
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "long.xml" || name.find(".partial") != std::string::npos) << name;
  }
}

// A write that fails is exit 1 and leaves nothing: /dev/full, a file-size
// limit, and standard output to /dev/full.
TEST(Trust, FailedWritesLeaveNothingAndExit1) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/d.xml") << R"(<diagram name="l" rate="16384" duration="10">
  <block name="s" type="Sine"><param name="frequency" value="3"/></block>
  <probe name="s" signal="s.out"/></diagram>)";
  const std::string exe = E2ESIM_EXE;
  EXPECT_EQ(
      WEXITSTATUS(std::system((exe + " run " + dir + "/d.xml -o /dev/full 2>/dev/null").c_str())),
      1);
  EXPECT_EQ(
      WEXITSTATUS(std::system((exe + " run " + dir + "/d.xml > /dev/full 2>/dev/null").c_str())),
      1);
  for (const char* command : {"check", "modes"})
    EXPECT_EQ(WEXITSTATUS(std::system(
                  (exe + " " + command + " " + dir + "/d.xml > /dev/full 2>/dev/null").c_str())),
              1)
        << command;
  EXPECT_EQ(WEXITSTATUS(std::system((exe + " list > /dev/full 2>/dev/null").c_str())), 1);
  EXPECT_EQ(WEXITSTATUS(std::system(
                ("ulimit -f 64; " + exe + " run " + dir + "/d.xml -o " + dir + "/o.csv 2>/dev/null")
                    .c_str())),
            1);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string(), "d.xml") << "left behind: " << e.path();
  // Past a file-size limit an HDF5 run and an HDF5 sweep say so, naming the
  // file asked for and the system's reason, and exit 1 (the sweep crashed
  // at exit inside HDF5; the run named its hidden temporary file).
  for (const std::string& args :
       {" run " + dir + "/d.xml -o " + dir + "/o.h5",
        " sweep " + dir + "/d.xml --seeds 8 --quiet -o " + dir + "/s.h5"}) {
    const std::string err = dir + "/err.txt";
    const int status = std::system(("ulimit -f 64; " + exe + args + " 2> " + err).c_str());
    ASSERT_TRUE(WIFEXITED(status)) << args;
    EXPECT_EQ(WEXITSTATUS(status), 1) << args;
    std::ifstream in(err);
    const std::string said((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(said.find("File too large"), std::string::npos) << said;
    EXPECT_EQ(said.find("/."), std::string::npos) << "a hidden file named: " << said;
    EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;
  }
}

// -o writes devices and pipes directly, follows links to regular files, and
// "-" is standard output.
TEST(Trust, OutputTargetsOtherThanRegularFilesAreWrittenDirectly) {
  const std::string dir = TempDir();
  std::ofstream(dir + "/d.xml") << R"(<diagram name="l" rate="10" duration="1">
  <block name="c" type="Constant"/><probe name="c" signal="c.out"/></diagram>)";
  const std::string d = dir + "/d.xml";
  EXPECT_EQ(RunCli("run " + d + " -o /dev/null").status, 0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  const CliResult dash = RunCli("run " + d + " -o -");
  EXPECT_EQ(dash.status, 0);
  EXPECT_EQ(dash.out.rfind("t,c\n0,1\n", 0), 0u) << dash.out;
  EXPECT_FALSE(fs::exists("-"));
  const CliResult devout = RunCli("run " + d + " -o /dev/stdout");
  EXPECT_EQ(devout.out, dash.out);
  std::ofstream(dir + "/target.csv") << "old\n";
  fs::create_symlink(dir + "/target.csv", dir + "/link.csv");
  EXPECT_EQ(RunCli("run " + d + " -o " + dir + "/link.csv").status, 0);
  EXPECT_TRUE(fs::is_symlink(dir + "/link.csv"));
  std::ifstream target(dir + "/target.csv");
  std::string first;
  std::getline(target, first);
  EXPECT_EQ(first, "t,c");
  // A named pipe.
  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const CliResult piped = RunCli("run " + d + " -o " + fifo + " & cat " + fifo);
  EXPECT_EQ(piped.out, dash.out);
  EXPECT_TRUE(fs::is_fifo(fifo));
}

// Diagrams and CSV files from standard input.
TEST(Trust, DiagramsAndCsvFilesReadFromStandardInput) {
  const std::string d = WriteTemp("d.xml", R"(<diagram name="l" rate="10" duration="1">
  <block name="c" type="Constant"/><probe name="c" signal="c.out"/></diagram>)");
  EXPECT_EQ(RunCli("check - < " + d).status, 0);
  EXPECT_EQ(RunCli("check /dev/stdin < " + d).status, 0);
  const CliResult r = RunCli("run " + d + " | " + E2ESIM_EXE + " asd - --segment 8");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("f,c\n", 0), 0u) << r.out;
}

// Boxes nested 100 deep load at once; one more is refused with a message.
TEST(Trust, NestingIsBoundedAndFast) {
  for (const int depth : {100, 101, 4000}) {
    std::ostringstream xml;
    xml << "<diagram name=\"n\" rate=\"10\" duration=\"1\">\n";
    xml << "<box name=\"B0\"><block name=\"c\" type=\"Constant\"/></box>\n";
    for (int i = 1; i < depth; ++i)
      xml << "<box name=\"B" << i << "\"><block name=\"b\" type=\"B" << i - 1 << "\"/></box>\n";
    xml << "<block name=\"top\" type=\"B" << depth - 1 << "\"/>\n</diagram>\n";
    const std::string path = WriteTemp("nest.xml", xml.str());
    const auto start = std::chrono::steady_clock::now();
    const CliResult r = RunCli("check " + path);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, 5) << depth;  // a bound against runaway, not a timing figure
    if (depth <= 100) {
      EXPECT_EQ(r.status, 0) << r.err;
    } else {
      EXPECT_EQ(r.status, 2);
      EXPECT_NE(r.err.find("boxes nested more than 100 deep"), std::string::npos) << r.err;
    }
  }
}

// An undamped mode has Q = ∞ and γ = 0, not a huge Q of either sign.
TEST(Trust, AnUndampedModeIsUndamped) {
  Model m = BuildXml(
      R"(<diagram name="u" rate="16384">
      <block name="m" type="RigidBody"><param name="preset" value="SOS"/></block></diagram>)",
      {.sets = {}, .events = {}, .rate = {}, .duration = {}, .seed = 0, .need_duration = false});
  const LinearModel lin = Linearize(m, {}, {});
  const auto modes = OscillatingModes(lin);
  ASSERT_EQ(modes.size(), 3u);
  for (const Mode& md : modes) {
    EXPECT_EQ(md.gamma, 0) << md.f_hz;
    EXPECT_TRUE(std::isinf(md.q) && md.q > 0) << md.q;
  }
}

}  // namespace

}  // namespace e2e::test
