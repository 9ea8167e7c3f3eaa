#include "tests/fuzz/Targets.h"

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "engine/analysis/Linearize.h"
#include "engine/compile/Compile.h"
#include "engine/compile/Fuse.h"
#include "engine/core/ParamScope.h"
#include "engine/diagram/Diagram.h"
#include "engine/io/Csv.h"
#include "engine/run/Simulator.h"
#include "engine/sweep/Sweep.h"
#include "engine/sweep/SweepFile.h"
#include "primitives/Registry.h"
#include "primitives/support/FilterDesign.h"
#include "primitives/support/Foton.h"

namespace e2e::fuzz {

namespace {

// The refusals a reader may answer with.
template <class F>
void Refusals(F f) {
  try {
    f();
  } catch (const DiagramError&) {
  } catch (const RunError&) {
  } catch (const ParamError&) {
  } catch (const std::invalid_argument&) {
  } catch (const DesignError&) {
  }
}

const Catalogue& FuzzPrimitives() {
  static const Catalogue c = [] {
    std::vector<const PrimitiveType*> types;
    for (const PrimitiveType* t : StandardPrimitives().types())
      if (t->type != "SeismicNoise") types.push_back(t);
    return Catalogue(types);
  }();
  return c;
}

}  // namespace

void Diagram(const std::string& data) {
  Refusals([&] {
    ModelOptions o;
    o.need_duration = false;
    Model m = BuildModel(LoadDiagramText(data, "/tmp/e2esim-fuzz/d.xml"), "fuzz.xml",
                         FuzzPrimitives(), o);
    FuseLinearBlocks(m);
    Simulator sim(m);
    const FlushSubnormals flush;
    for (long k = 0; k < 64 && k < std::max(m.steps, 1L); ++k) sim.Step();
    sim.CheckFinite();
  });
}

void Expression(const std::string& data) {
  Refusals([&] {
    ParamScope top;
    top.Define("a", "2", {"f", 1});
    top.Define("b", "a*3", {"f", 2});
    top.Define("self", "self", {"f", 3});
    ParamScope inner(&top);
    inner.Define("c", data, {"f", 4}, &top);
    inner.Number(data, {"f", 5});
    inner.Number("c + 1", {"f", 6});
    inner.Matrix(data, {"f", 7});
  });
}

void Foton(const std::string& data) {
  Refusals([&] {
    const FotonFile f = ParseFoton(data, "fuzz.txt");
    for (const auto& [name, sections] : f.modules)
      for (const FotonSection& s : sections) {
        if (!s.defined) continue;
        Refusals([&] { s.ToCascade(); });
        if (!s.design.empty()) Design(s.design);
      }
  });
}

void Design(const std::string& data) {
  Refusals([&] { Bilinear(ParseDesign(data), 16384); });
}

void Sweep(const std::string& data) {
  // The diagram, written once where the sweep reads it.
  static const std::string diagram = [] {
    const std::string dir = "/tmp/e2esim-fuzz";
    std::filesystem::create_directories(dir);
    const std::string path = dir + "/sweep.xml";
    std::ofstream(path) << R"x(<diagram name="s" rate="fs" duration="T">
  <param name="fs" value="256"/><param name="T" value="1"/><param name="k" value="1"/>
  <param name="M" value="1;1"/><param name="every" value="2"/><param name="slow" value="4"/>
  <block name="g" type="WhiteNoise"><param name="sigma" value="k"/></block>
  <block name="f" type="Filter"><param name="design" value="zpk([],[2;2],k,&quot;n&quot;)"/></block>
  <block name="m" type="Matrix"><param name="rows" value="M"/></block>
  <block name="d" type="Decimate"><param name="factor" value="slow"/>
    <param name="filter" value="none"/></block>
  <block name="s" type="Sine"><param name="frequency" value="k"/></block>
  <connect from="g.out" to="f.in"/><connect from="f.out" to="m.in1"/>
  <connect from="s.out" to="d.in"/>
  <probe signal="m.out*" every="every"/><probe name="z" signal="d.out"/>
</diagram>)x";
    return path;
  }();
  Refusals([&] {
    SweepDefinition d;
    d.diagram = diagram;
    std::string members;
    std::istringstream lines(data);
    for (std::string line; std::getline(lines, line);) {
      const size_t space = line.find(' ');
      const std::string key = line.substr(0, space);
      const std::string value = space == std::string::npos ? "" : line.substr(space + 1);
      // The target's own reading of numbers: a value out of range is not an
      // input the sweep ever sees (the command line refuses it first).
      auto number = [&](auto read) {
        try {
          return read(value);
        } catch (const std::out_of_range&) {
          throw std::invalid_argument(value);
        }
      };
      auto whole = [&] { return number([](const std::string& v) { return std::stol(v); }); };
      auto real = [&] { return number([](const std::string& v) { return std::stod(v); }); };
      if (key == "set") {
        d.axes.push_back(ParseSweepAxis(value));
      } else if (key == "seeds") {
        d.seeds = whole();
      } else if (key == "seed") {
        d.base_seed = number([](const std::string& v) { return std::stoull(v); });
      } else if (key == "duration") {
        d.duration = real();
      } else if (key == "rate") {
        d.rate = real();
      } else if (key == "probe") {
        d.probes.push_back(value);
      } else if (key == "reduce") {
        d.reduce = ParseReduce(value);
      } else if (key == "segment") {
        const long n = whole();
        if (n < 0) return;
        d.welch.segment = static_cast<size_t>(n);
      } else if (key == "members") {
        members = value;
      }
    }
    d.Check();
    if (d.settings() > 16) return;  // each setting is built: keep an input fast
    SweepRunner runner(d, FuzzPrimitives());
    long from = 0, to = runner.definition().members();
    if (!members.empty()) std::tie(from, to) = ParseMemberRange(members, to);
    SweepRunner::Worker worker;
    int polls = 0;
    worker.stop = [&] { return ++polls > 2; };
    for (long m = from; m < to && m < from + 3; ++m, polls = 0) runner.Run(m, worker);
  });
}

namespace {

// The bytes read as choices; past the end every choice is 0.
class Choices {
 public:
  explicit Choices(const std::string& d) : d_(d) {}
  int Next(int n) { return i_ < d_.size() ? static_cast<unsigned char>(d_[i_++]) % n : 0; }
  // A number: ordinary values and the extremes that broke things before.
  std::string Value() {
    static const char* const kValues[] = {
        "1",      "0",     "-1",    "0.5",  "2",    "1e-3", "1e3",    "1e-12", "1e12",
        "1e-300", "1e300", "3.7",   "-40",  "1e6",  "7e10", "16384",  "0.999", "1e-6",
        "-1e-3",  "39.6",  "0.014", "5e-6", "4000", "0.25", "-2.5e4", "1e-9"};
    return kValues[Next(sizeof kValues / sizeof *kValues)];
  }
  std::string Positive() {
    static const char* const kValues[] = {"1",      "0.5",   "2",    "1e-3", "1e3",  "1e-12",
                                          "1e12",   "3.7",   "1e6",  "39.6", "4000", "0.25",
                                          "1e-300", "1e300", "1e-9", "0.014"};
    return kValues[Next(sizeof kValues / sizeof *kValues)];
  }

 private:
  const std::string& d_;
  size_t i_ = 0;
};

// Builds, compiles for a run, runs a few steps, and analyses.
void BuildRunAnalyse(const std::string& xml, long steps, bool analyse) {
  if (std::getenv("E2ESIM_FUZZ_SHOW")) std::fputs(xml.c_str(), stderr);  // what a finding built
  ModelOptions o;
  o.need_duration = false;
  Model m =
      BuildModel(LoadDiagramText(xml, "/tmp/e2esim-fuzz/g.xml"), "fuzz.xml", FuzzPrimitives(), o);
  if (analyse && m.blocks.size() < 64) {
    Refusals([&] {
      const LinearModel lin = Linearize(m, {}, {});
      if (lin.A.rows() <= 200) OscillatingModes(lin);
    });
  }
  const Program program = Compile(std::move(m), {});
  Simulator sim(program);
  const FlushSubnormals flush;
  for (long k = 0; k < steps; ++k) sim.Step();
  sim.CheckFinite();
}

}  // namespace

void Continuous(const std::string& data) {
  Choices c(data);
  static const char* const kRates[] = {"256", "1024", "16384", "65536"};
  std::string xml = fmt::format(R"(<diagram name="g" rate="{}" duration="1">
  <block name="u" type="Sine"><param name="frequency" value="{}"/></block>
)",
                                kRates[c.Next(4)], c.Positive());
  // Each block: its inputs (wired below) and its output.
  struct Made {
    std::string name;
    std::vector<std::string> inputs;
    std::string output;
  };
  std::vector<Made> made;
  const int n = 1 + c.Next(6);
  for (int b = 0; b < n; ++b) {
    const std::string name = fmt::format("b{}", b);
    switch (c.Next(8)) {
      case 0:
        xml += fmt::format(
            "  <block name=\"{}\" type=\"RigidBody\"><param name=\"preset\" value=\"{}\"/>"
            "<param name=\"m\" value=\"{}\"/></block>\n",
            name, c.Next(2) ? "SOS" : "LOS", c.Positive());
        made.push_back({name, {"F_x", "x_sp", "tau_pitch"}, c.Next(2) ? "x" : "pitch"});
        break;
      case 1: {
        const int k = 1 + c.Next(3);
        std::string a, b2, cc;
        for (int i = 0; i < k; ++i) {
          for (int j = 0; j < k; ++j) a += (j ? " " : "") + c.Value();
          a += i + 1 < k ? ";" : "";
          b2 += c.Value() + (i + 1 < k ? ";" : "");
          cc += (i ? " " : "") + c.Value();
        }
        xml += fmt::format(
            "  <block name=\"{}\" type=\"StateSpace\"><param name=\"A\" value=\"{}\"/>"
            "<param name=\"B\" value=\"{}\"/><param name=\"C\" value=\"{}\"/>"
            "<param name=\"D\" value=\"{}\"/></block>\n",
            name, a, b2, cc, c.Next(2) ? "0" : c.Value());
        made.push_back({name, {"in1"}, "out1"});
        break;
      }
      case 2: {
        std::string den = "1";
        for (int i = 0, k = 1 + c.Next(6); i < k; ++i) den += " " + c.Positive();
        xml += fmt::format(
            "  <block name=\"{}\" type=\"TransferFunction\"><param name=\"num\" "
            "value=\"{}\"/><param name=\"den\" value=\"{}\"/></block>\n",
            name, c.Value(), den);
        made.push_back({name, {"in"}, "out"});
        break;
      }
      case 3:
        xml += fmt::format("  <block name=\"{}\" type=\"Integrator\"/>\n", name);
        made.push_back({name, {"in"}, "out"});
        break;
      case 4:
        xml += fmt::format(
            "  <block name=\"{}\" type=\"Gain\"><param name=\"k\" value=\"{}\"/></block>\n", name,
            c.Value());
        made.push_back({name, {"in"}, "out"});
        break;
      case 5:
        xml += fmt::format("  <block name=\"{}\" type=\"Sum\"/>\n", name);
        made.push_back({name, {"in1", "in2"}, "out"});
        break;
      case 6: {
        static const char* const kDesigns[] = {"zpk([0],[30;30],6.28,&quot;n&quot;)",
                                               "zpk([1],[10],1,&quot;n&quot;)",
                                               "butter(&quot;LowPass&quot;,4,10)", "gain(3)"};
        xml += fmt::format(
            "  <block name=\"{}\" type=\"Filter\"><param name=\"design\" "
            "value=\"{}\"/></block>\n",
            name, kDesigns[c.Next(4)]);
        made.push_back({name, {"in"}, "out"});
        break;
      }
      default:
        xml += fmt::format("  <block name=\"{}\" type=\"Delay\"/>\n", name);
        made.push_back({name, {"in"}, "out"});
    }
  }
  // Each input from the drive or any block's output (loops allowed), or
  // left open.
  for (const Made& m : made)
    for (const std::string& in : m.inputs) {
      const int from = c.Next(static_cast<int>(made.size()) + 2);
      if (from == 0) continue;
      const std::string source =
          from == 1 ? std::string("u.out") : made[from - 2].name + "." + made[from - 2].output;
      xml += fmt::format("  <connect from=\"{}\" to=\"{}.{}\"/>\n", source, m.name, in);
    }
  xml += fmt::format("  <probe name=\"y\" signal=\"{}.{}\"/>\n</diagram>\n", made.back().name,
                     made.back().output);
  Refusals([&] { BuildRunAnalyse(xml, 64, true); });
}

void Light(const std::string& data) {
  Choices c(data);
  std::string xml = fmt::format(R"(<diagram name="l" rate="16384" duration="1">
  <block name="laser" type="Laser"><param name="power" value="{}"/></block>
  <block name="u" type="Sine"><param name="frequency" value="{}"/>
    <param name="amplitude" value="1e-12"/></block>
)",
                                c.Positive(), c.Positive());
  std::vector<std::string> free_ports;  // optical ports not joined yet
  std::string last = "laser.out";
  for (int k = 0, n = c.Next(3); k < n; ++k) {  // modulators in series after the laser
    static const char* const kFmod[] = {"9e6", "45e6", "1e6", "24.0e6", "3.14159e6"};
    xml += fmt::format(
        "  <block name=\"mod{}\" type=\"Modulator\"><param name=\"f_mod\" value=\"{}\"/>"
        "<param name=\"depth\" value=\"{}\"/><param name=\"order\" value=\"{}\"/></block>\n",
        k, kFmod[c.Next(5)], c.Next(2) ? "0.1" : "1.5", 1 + c.Next(3));
    xml += fmt::format("  <connect from=\"{}\" to=\"mod{}.in\"/>\n", last, k);
    last = fmt::format("mod{}.out", k);
  }
  free_ports.push_back(last);
  std::vector<std::string> probes;
  for (int k = 0, n = 1 + c.Next(7); k < n; ++k) {
    const std::string name = fmt::format("o{}", k);
    switch (c.Next(5)) {
      case 0:
        xml += fmt::format(
            "  <block name=\"{}\" type=\"Mirror\"><param name=\"T\" value=\"{}\"/>"
            "<param name=\"loss\" value=\"{}\"/></block>\n",
            name, c.Next(4) ? c.Positive() : "0", c.Next(2) ? "0" : "1e-6");
        for (const char* p : {"front", "back"}) free_ports.push_back(name + "." + p);
        if (c.Next(2)) xml += fmt::format("  <connect from=\"u.out\" to=\"{}.x\"/>\n", name);
        break;
      case 1:
        xml += fmt::format(
            "  <block name=\"{}\" type=\"BeamSplitter\"><param name=\"T\" "
            "value=\"{}\"/></block>\n",
            name, c.Next(2) ? "0.5" : c.Positive());
        for (const char* p : {"front1", "front2", "back1", "back2"})
          free_ports.push_back(name + "." + p);
        break;
      case 2:
        xml += fmt::format(
            "  <block name=\"{}\" type=\"Space\"><param name=\"length\" "
            "value=\"{}\"/></block>\n",
            name, c.Positive());
        for (const char* p : {"a", "b"}) free_ports.push_back(name + "." + p);
        break;
      case 3:
        xml += fmt::format(
            "  <block name=\"{}\" type=\"Photodiode\"><param name=\"f_demod\" "
            "value=\"{}\"/></block>\n",
            name, c.Next(2) ? "0" : "9e6");
        for (const char* p : {"in", "out"}) free_ports.push_back(name + "." + p);
        probes.push_back(name + ".P");
        break;
      default:
        xml += fmt::format("  <block name=\"{}\" type=\"Isolator\"/>\n", name);
        for (const char* p : {"in", "out", "reject"}) free_ports.push_back(name + "." + p);
    }
  }
  // Joins: pairs of free ports, each port at most once.
  for (int j = 0, n = c.Next(static_cast<int>(free_ports.size())) + 1;
       j < n && free_ports.size() >= 2; ++j) {
    const int a = c.Next(static_cast<int>(free_ports.size()));
    const std::string pa = free_ports[a];
    free_ports.erase(free_ports.begin() + a);
    const int b = c.Next(static_cast<int>(free_ports.size()));
    xml += fmt::format("  <connect from=\"{}\" to=\"{}\"/>\n", pa, free_ports[b]);
    free_ports.erase(free_ports.begin() + b);
  }
  for (const std::string& p : probes) xml += fmt::format("  <probe signal=\"{}\"/>\n", p);
  xml += "</diagram>\n";
  Refusals([&] { BuildRunAnalyse(xml, 16, true); });
}

void Csv(const std::string& data) {
  Refusals([&] { ParseCsv(data, "fuzz.csv", false); });
  Refusals([&] { ParseCsv(data, "fuzz.csv", true); });
}

}  // namespace e2e::fuzz
