#include "tests/fuzz/Targets.h"

#include <stdexcept>

#include "engine/compile/Fuse.h"
#include "engine/core/ParamScope.h"
#include "engine/diagram/Diagram.h"
#include "engine/io/Csv.h"
#include "engine/run/Simulator.h"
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

void Csv(const std::string& data) {
  Refusals([&] { ParseCsv(data, "fuzz.csv", false); });
  Refusals([&] { ParseCsv(data, "fuzz.csv", true); });
}

}  // namespace e2e::fuzz
