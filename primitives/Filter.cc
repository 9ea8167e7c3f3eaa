#include "primitives/Filter.h"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "engine/core/ParamScope.h"
#include "engine/io/ReadFile.h"
#include "primitives/support/FilterDesign.h"
#include "primitives/support/Foton.h"

namespace e2e {

namespace {
Signature FilterSignature(const Cascade& c, bool linear) {
  Signature s;
  s.In("in").Out("out", "", c.DirectGain() != 0 ? Through::All : Through::None);
  for (size_t j = 0; j < c.sections.size(); ++j)
    s.State("sec" + std::to_string(j + 1) + ".x1").State("sec" + std::to_string(j + 1) + ".x2");
  return s.Scratch(static_cast<int>(c.sections.size())).Linear(linear);
}
}  // namespace

namespace {
std::vector<double> FilterConstants(const Cascade& c, double offset, double gain, double limit) {
  std::vector<double> k = {offset, gain, limit};
  for (const Section& s : c.sections) k.insert(k.end(), {s.b0, s.c0, s.c1, s.d0, s.d1});
  return k;
}
}  // namespace

Filter::Filter(Cascade cascade, double offset, double gain, double limit)
    : Bodied(FilterSignature(cascade, limit == 0), FilterConstants(cascade, offset, gain, limit)),
      offset_(offset),
      gain_(gain),
      limit_(limit),
      count_(static_cast<int>(cascade.sections.size())),
      feedthrough_(cascade.DirectGain() != 0),
      cascade_(std::move(cascade)) {}

std::vector<ParamSpec> FilterParams(bool with_roots) {
  std::vector<ParamSpec> p;
  if (with_roots) {
    p = {Text("zeros", "", "s-plane zeros in the units of plane; complex as a+bi with conjugate"),
         Text("poles", "", "s-plane poles, as zeros"),
         Num("gain", "1", "", "zpk gain (plane n: the DC gain)"),
         Text("plane", "n", "s (rad/s), f (Hz, gain as given) or n (Hz, DC-normalized)")
             .OneOf({"s", "f", "n"})};
  }
  std::vector<ParamSpec> rest = {
      MatrixParam("sos", "sections b0 b1 b2 a0 a1 a2; ..."),
      Text("design", "", "foton design string, e.g. zpk([1],[10;10],1,\"n\")*gain(3)"),
      Text("foton", "", "CDS filter file"),
      Text("module", "", "filter module (bank) in the foton file"),
      Text("sections", "", "engaged sections of the module, e.g. \"1 2 5\" (FM1…FM10); \"\": none"),
      Num("prewarp", "0", "Hz",
          "0: every root at its own frequency, as foton; F: exact at F only; -1: plain")};
  p.insert(p.end(), rest.begin(), rest.end());
  return p;
}

std::vector<Complex> RootsParam(const Params& p, const std::string& name) {
  std::vector<Complex> roots;
  for (const std::string& w : SplitWords(p.Text(name))) {
    Complex c;
    if (ParseComplex(w, &c))
      roots.push_back(c);
    else
      roots.push_back(p.Evaluate(w, name));
  }
  return roots;
}

namespace {

Cascade FotonCascade(const Params& p, const BuildContext& c) {
  const FotonModule m = ReadFotonModule(p, c);
  Cascade out;
  for (const int fm : m.engaged) {
    const Cascade part = m.fms[fm - 1].ToCascade();
    out.sections.insert(out.sections.end(), part.sections.begin(), part.sections.end());
  }
  return out;
}

}  // namespace

std::vector<int> FotonModule::Parse(const Params& p, const std::string& param) const {
  std::vector<int> list;
  for (const std::string& w : SplitWords(p.Text(param))) {
    double v;
    try {
      v = p.Evaluate(w, param);
    } catch (const DiagramError&) {
      throw ParamError(param, "'" + w + "' is not a section number 1–10");
    }
    if (v < 1 || v > 10 || v != static_cast<int>(v))
      throw ParamError(param, "section index " + w + " is outside 1–10");
    const int fm = static_cast<int>(v);
    if (std::find(list.begin(), list.end(), fm) != list.end())
      throw ParamError(param, "FM" + std::to_string(fm) + " is listed twice");
    if (!fms[fm - 1].defined)
      throw ParamError(param, "FM" + w + " of module '" + module + "' is empty in '" + path + "'");
    list.push_back(fm);
  }
  return list;
}

FotonModule ReadFotonModule(const Params& p, const BuildContext& c) {
  namespace fs = std::filesystem;
  const fs::path path = c.Resolve(p.Text("foton"));
  if (!IsRegularFile(path))
    throw ParamError("foton", "foton file '" + path.string() + "' not found");
  const FotonFile file = ReadFoton(path.string());
  for (const Warning& w : file.warnings) c.Warn(w.where, w.message);
  if (!p.Given("module")) throw ParamError("foton", "a foton filter needs module=\"…\"");
  const std::string& module = p.Text("module");
  auto it = file.modules.find(module);
  if (it == file.modules.end()) {
    std::string names;
    for (const auto& [m, s] : file.modules) names += (names.empty() ? "" : ", ") + m;
    throw ParamError(
        "module", "no module '" + module + "' in '" + path.string() + "' (modules: " + names + ")");
  }
  // The module's own sampling line, else the file's; a file with neither is
  // taken at the diagram's rate, with a warning.
  double rate = file.rate;
  int rate_line = file.rate_line;
  if (auto m = file.module_rate.find(module); m != file.module_rate.end())
    rate = m->second.hz, rate_line = m->second.line;
  if (rate == 0)
    c.Warn({path.string(), 0}, fmt::format("no sampling rate for module '{}'; its coefficients "
                                           "are taken as designed for {:g} Hz, the diagram's "
                                           "rate",
                                           module, c.rate));
  else if (rate != c.rate)
    throw ParamError("foton", fmt::format("'{}' (line {}) samples module '{}' at {:g} Hz, the "
                                          "diagram at {:g} Hz",
                                          path.string(), rate_line, module, rate, c.rate));
  if (!p.Given("sections"))
    throw ParamError("sections",
                     "sections must name the engaged filters, e.g. \"1 2 5\" (FM1…FM10), or be "
                     "\"\" for none");
  // An empty list engages nothing: the module passes its input (with its
  // offset, gain and limit).
  FotonModule out;
  out.fms = it->second;
  out.path = path.string();
  out.module = module;
  out.engaged = out.Parse(p, "sections");
  return out;
}

Cascade DesignCascade(const Params& p, const BuildContext& c, double prewarp) {
  const std::string& text = p.Text("design");
  try {
    const DesignNames names = [&](const std::string& e) { return p.Evaluate(e, "design"); };
    std::vector<std::string> notes;
    Cascade out = Bilinear(ParseDesign(text, c.rate, names, &notes), c.rate, prewarp);
    for (const std::string& n : notes) c.Warn(p.Where("design"), "in design '" + text + "': " + n);
    return out;
  } catch (const DesignError& e) {
    throw ParamError("design", "in design '" + text + "' at character " +
                                   std::to_string(e.position() + 1) + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw ParamError("design", "design '" + text + "': " + e.what());
  }
}

Cascade CascadeFromParams(const Params& p, const BuildContext& c, bool with_roots) {
  const bool roots = with_roots && (p.Given("zeros") || p.Given("poles"));
  const int ways = roots + p.Given("sos") + p.Given("design") + p.Given("foton");
  if (ways > 1)
    throw ParamError(p.Given("foton") ? "foton" : (p.Given("design") ? "design" : "sos"),
                     "give one of zeros/poles, sos, design or foton, not several");
  const double prewarp = p.Number("prewarp");
  if (!(prewarp == kPrewarpNone || (prewarp >= 0 && prewarp < c.rate / 2)))
    throw ParamError("prewarp",
                     "prewarp must be 0 (each root, as foton), a frequency below Nyquist, or -1 "
                     "(the plain transform)");
  try {
    if (roots) {
      try {
        return Bilinear(ZpkFromRoots(RootsParam(p, "zeros"), RootsParam(p, "poles"),
                                     p.Number("gain"), p.Text("plane")),
                        c.rate, prewarp);
      } catch (const std::invalid_argument& e) {
        throw ParamError(p.Given("poles") ? "poles" : "zeros", e.what());
      }
    }
    if (p.Given("sos")) {
      std::vector<std::array<double, 6>> rows;
      for (const auto& r : p.Matrix("sos")) {
        if (r.size() != 6)
          throw ParamError("sos", "each section needs 6 numbers b0 b1 b2 a0 a1 a2; one has " +
                                      std::to_string(r.size()));
        rows.push_back({r[0], r[1], r[2], r[3], r[4], r[5]});
      }
      if (rows.empty()) throw ParamError("sos", "sos needs at least one section");
      try {
        return FromSos(rows);
      } catch (const std::invalid_argument& e) {
        throw ParamError("sos", e.what());
      }
    }
    if (p.Given("design")) return DesignCascade(p, c, prewarp);
    if (p.Given("foton")) return FotonCascade(p, c);
  } catch (const std::invalid_argument& e) {
    throw ParamError("sos", e.what());
  }
  if (with_roots) throw ParamError("poles", "a Filter needs zeros/poles, sos, design or foton");
  return Cascade{};  // a FilterBank with nothing engaged passes its input
}

extern const PrimitiveType kFilter{
    "Filter",
    "digital IIR filter: second-order sections in delta form",
    FilterParams(true),
    [](const Params& p, const BuildContext& c) -> std::unique_ptr<Block> {
      return std::make_unique<Filter>(CascadeFromParams(p, c, true));
    },
    {{"poles", "1"}}};

}  // namespace e2e
