#include "tests/fuzz/Targets.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <tuple>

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

void Csv(const std::string& data) {
  Refusals([&] { ParseCsv(data, "fuzz.csv", false); });
  Refusals([&] { ParseCsv(data, "fuzz.csv", true); });
}

}  // namespace e2e::fuzz
