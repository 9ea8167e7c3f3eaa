// Flattening: boxes are expanded into primitives named by dotted paths. Every
// port of every instance is a node ("sus.mirror.x", "sus.in"); a connect makes
// one node drive another. A box's port is a node of its own, driven from one
// side and read from the other, so after expansion each primitive input is
// traced back through box ports to the primitive output that drives it.
#include "engine/model/Model.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <set>
#include <tuple>

#include "engine/core/Body.h"
#include "engine/core/ParamScope.h"
#include "engine/diagram/Diagram.h"
#include "engine/model/Continuous.h"
#include "engine/model/Optics.h"
#include "engine/model/Scheduler.h"

namespace e2e {

namespace {

constexpr double kMaxSteps = 4611686018427387904.0;  // 2^62
constexpr long kMaxDecimation = 4096;                // a probe's decimate="N"
constexpr double kMaxRate = 1e12;                    // Hz
constexpr size_t kMaxDepth = 100;                    // boxes within boxes

enum class NodeKind { PrimOut, PrimIn, BoxIn, BoxOut };

struct Node {
  NodeKind kind;
  int block = -1;  // for primitive ports
  int port = -1;
};

struct Driver {
  std::string node;
  SourceLocation where;
};

std::string Join(const std::vector<std::string>& items, const std::string& sep = ", ") {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string Suggest(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string near = NearestName(word, candidates);
  return near.empty() ? "" : " (did you mean '" + near + "'?)";
}

// Why a box the diagram names is unknown: its library file is not included.
std::string NotIncluded(const std::string& file) {
  return "a box of the library's " + file +
         ", which this diagram does not include (add <include file=\"" + file + "\"/>)";
}

bool IsWildcard(const std::string& s) { return s.find_first_of("*?") != std::string::npos; }

// One end of a connect that carries light.
struct LightEnd {
  std::string node;           // its full name
  int block = -1, port = -1;  // a component's optical port; -1: a box's port
  bool inside = false;        // a box's own port, named from inside the box
  std::string text;           // as the connect writes it
};

class Flattener {
 public:
  Flattener(const Diagram& d, const std::string& file, const Catalogue& primitives,
            const ModelOptions& o, Model& m)
      : diagram_(d), primitives_(primitives), options_(o), model_(m) {
    model_.file = file;
  }

  void Run() {
    // The diagram's own parameters, with --set overrides of plain names.
    for (const ParamDef& p : diagram_.top.params) globals_.Define(p.name, p.value, p.where);
    for (const auto& [name, value] : options_.sets) {
      if (name.find('.') != std::string::npos) continue;
      if (!globals_.Has(name))
        throw DiagramError(AtSetting("set " + name),
                           name == "rate" ? "'rate' is the run's rate, not a parameter of the "
                                            "diagram: set the run's rate instead"
                                          : "the diagram has no parameter '" + name + "'");
      globals_.Define(name, value, AtSetting("set " + name));
      used_sets_.insert(name);
    }
    for (const ParamDef& p : diagram_.top.params) {
      auto set = options_.sets.find(p.name);
      model_.parameters.push_back({p.name, set == options_.sets.end() ? p.value : set->second});
    }
    model_.sets = options_.sets;
    model_.seed = options_.seed;
    ReadTiming();
    // `rate`, the diagram's rate in Hz, is a name every expression may use
    // (sigma="1e-9*sqrt(rate/2)"), unless the diagram has a parameter of
    // that name.
    if (!globals_.Has("rate"))
      globals_.Define("rate", fmt::format("{:.17g}", model_.rate), diagram_.rate_where);
    context_.rate = model_.rate;
    context_.steps = model_.steps;
    context_.warnings = &model_.warnings;

    Expand(diagram_.top, "", globals_, {});
    for (const auto& [name, value] : options_.sets)
      if (!used_sets_.count(name))
        throw DiagramError(AtSetting("set " + name), "there is no block parameter of that path");
    Wire();
    ReadIntegrator();
    JoinLight();
    if (options_.optics) FormOpticalNetworks(model_, links_);  // engine/model/Optics.h
    FormContinuousGroups(model_);                              // engine/model/Continuous.h
    model_.order = ScheduleOrder(model_);
  }

 private:
  void ReadIntegrator() {
    const SourceLocation where = diagram_.top.where;
    if (!diagram_.integrator.empty() && diagram_.integrator != "rk4")
      throw DiagramError(where, "integrator=\"" + diagram_.integrator +
                                    "\" is not one there is (rk4: the classical fourth-order "
                                    "Runge–Kutta, for nonlinear continuous groups)");
    if (diagram_.substeps.empty()) return;
    const double n = globals_.Number(diagram_.substeps, where);
    if (!(n >= 1 && n <= 1e6 && n == std::floor(n)))
      throw DiagramError(where, fmt::format("substeps must be a whole number from 1 to 1e6, not "
                                            "{:g}",
                                            n));
    model_.integrator.substeps = static_cast<int>(n);
  }

  void ReadTiming() {
    const SourceLocation rate_where = options_.rate ? AtSetting("rate") : diagram_.rate_where;
    if (options_.rate) {
      model_.rate = *options_.rate;
    } else if (!diagram_.dt.empty()) {
      const double dt = globals_.Number(diagram_.dt, diagram_.rate_where);
      if (!(dt > 0)) throw DiagramError(diagram_.rate_where, "dt must be positive");
      model_.rate = 1.0 / dt;
    } else {
      model_.rate = globals_.Number(diagram_.rate, diagram_.rate_where);
    }
    if (!(model_.rate > 0) || !std::isfinite(model_.rate))
      throw DiagramError(rate_where, "the rate must be a positive, finite number of Hz, not " +
                                         fmt::format("{:g}", model_.rate));
    if (model_.rate > kMaxRate)
      throw DiagramError(rate_where, fmt::format("the rate {:g} Hz is above the most there is "
                                                 "({:g} Hz)",
                                                 model_.rate, kMaxRate));
    const SourceLocation duration_where =
        options_.duration ? AtSetting("duration") : diagram_.duration_where;
    bool have_duration = true;
    if (options_.duration) {
      model_.duration = *options_.duration;
    } else if (!diagram_.duration.empty()) {
      model_.duration = globals_.Number(diagram_.duration, diagram_.duration_where);
    } else if (options_.need_duration) {
      throw DiagramError(diagram_.duration_where,
                         "no duration: give duration=\"…\" on <diagram> or --duration");
    } else {
      have_duration = false;
    }
    if (have_duration && (!(model_.duration > 0) || !std::isfinite(model_.duration)))
      throw DiagramError(duration_where,
                         "the duration must be a positive, finite number of "
                         "seconds, not " +
                             fmt::format("{:g}", model_.duration));
    const double steps = std::round(model_.duration * model_.rate);
    if (steps > kMaxSteps)
      throw DiagramError(duration_where,
                         fmt::format("{:g} s at {:g} Hz is {:.3g} steps, more than a run may "
                                     "take (2^62 = {:.3g})",
                                     model_.duration, model_.rate, steps, kMaxSteps));
    model_.steps = static_cast<long>(steps);
    if (have_duration && model_.steps < 1)
      throw DiagramError(duration_where,
                         fmt::format("the duration {:g} s is shorter than one step ({:g} s)",
                                     model_.duration, 1 / model_.rate));
  }

  // Values at the use site, with --set overrides of "path.param".
  std::map<std::string, ParamDef> UseSiteParams(const BlockDef& b, const std::string& path) {
    std::map<std::string, ParamDef> given;
    for (const ParamDef& p : b.params) {
      if (given.count(p.name))
        throw DiagramError(p.where, "parameter '" + p.name + "' is given twice");
      given[p.name] = p;
    }
    for (const auto& [name, value] : options_.sets) {
      if (name.rfind(path + ".", 0) != 0) continue;
      const std::string param = name.substr(path.size() + 1);
      if (param.find('.') != std::string::npos) continue;
      given[param] = {param, value, AtSetting("set " + name), {}};
      pending_sets_[param] = name;
    }
    return given;
  }

  // Each declared range (<param … range="…">) holds for this instance's
  // value: refused where the value was given (the use site's line, --set) or
  // at the default's line.
  static void CheckRanges(const BoxDef& box, const std::string& path, const BlockDef& b,
                          const std::map<std::string, ParamDef>& given, const ParamScope& scope) {
    for (const ParamDef& p : box.params) {
      if (!p.range) continue;
      const auto g = given.find(p.name);
      const SourceLocation at = g == given.end() ? p.where
                                : g->second.where.line || !g->second.where.file.empty() ||
                                        !g->second.where.setting.empty()
                                    ? g->second.where
                                    : b.where;
      const double v = scope.Number(p.name, at);
      if (!p.range->Holds(v))
        throw DiagramError(at, fmt::format("box '{}' parameter '{}' is {:g} in '{}', outside its "
                                           "range {}",
                                           box.name, p.name, v, path, p.range->text));
    }
  }

  void MarkSetUsed(const std::string& param) {
    auto it = pending_sets_.find(param);
    if (it != pending_sets_.end()) used_sets_.insert(it->second);
  }

  // The period of a block or instance: its rate="…", which divides the
  // diagram's rate, or the enclosing one's.
  long PeriodOf(const BlockDef& b, const std::string& path, const ParamScope& scope,
                long outer) const {
    if (b.rate.empty()) return outer;
    const double rate = scope.Number(b.rate, b.where);
    if (!(rate > 0) || !std::isfinite(rate))
      throw DiagramError(b.where, fmt::format("the rate of '{}' must be a positive number of Hz, "
                                              "not {:g}",
                                              path, rate));
    const double ratio = model_.rate / rate;
    const double whole = std::round(ratio);
    if (whole < 1 || std::fabs(ratio - whole) > 1e-9 * ratio)
      throw DiagramError(b.where,
                         fmt::format("the rate of '{}', {:g} Hz, does not divide the diagram's "
                                     "rate {:g} Hz{}",
                                     path, rate, model_.rate,
                                     ratio >= 1 ? fmt::format(" (the nearest that does: {:.9g} Hz)",
                                                              model_.rate / whole)
                                                : std::string(" (it is faster)")));
    const long period = static_cast<long>(whole);
    if (period % outer != 0 && outer > 1)
      throw DiagramError(b.where,
                         fmt::format("'{}' at {:g} Hz sits in an instance that runs at {:g} Hz; "
                                     "a block inside runs at that rate or a slower one it divides",
                                     path, rate, model_.rate / outer));
    return period;
  }

  const BlockDef& SelectedType(const BlockDef& b, const ParamScope& scope) {
    if (b.type.size() < 2 || b.type.front() != '{' || b.type.back() != '}') return b;
    const std::string name = b.type.substr(1, b.type.size() - 2);
    if (!scope.Has(name))
      throw DiagramError(b.where, "block '" + b.name + "' takes its type from the parameter '" +
                                      name + "', and there is none of that name here");
    BlockDef& chosen = selected_.emplace_back(b);
    chosen.type = scope.Resolve(name, b.where).text;
    if (!primitives_.Find(chosen.type) && !diagram_.boxes.count(chosen.type)) {
      std::vector<std::string> all = primitives_.Names();
      for (const auto& [n, def] : diagram_.boxes) all.push_back(n);
      const std::string file = LibraryFileOfBox(chosen.type);
      throw DiagramError(
          b.where, "block '" + b.name + "': the parameter '" + name + "' names '" + chosen.type +
                       "', " +
                       (file.empty() ? "which is no block type" + Suggest(chosen.type, all)
                                     : NotIncluded(file)));
    }
    return chosen;
  }

  void Expand(const BoxDef& box, const std::string& prefix, const ParamScope& scope,
              std::vector<std::string> stack, long period = 1) {
    std::map<std::string, SourceLocation> names;
    for (const BlockDef& written : box.blocks) {
      // type="{name}": the type is the text of the parameter `name` where
      // the block is written — a box's parameter that selects its parts.
      const BlockDef& b = SelectedType(written, scope);
      if (names.count(b.name))
        throw DiagramError(b.where, "duplicate block name '" + b.name + "' (first at line " +
                                        std::to_string(names[b.name].line) + ")");
      names[b.name] = b.where;
      const std::string path = prefix + b.name;
      pending_sets_.clear();
      auto given = UseSiteParams(b, path);
      const long own = PeriodOf(b, path, scope, period);
      if (const PrimitiveType* info = primitives_.Find(b.type)) {
        AddPrimitive(*info, b, path, scope, given, own);
      } else if (auto it = diagram_.boxes.find(b.type); it != diagram_.boxes.end()) {
        const BoxDef& inner = *it->second;
        std::vector<std::string> chain = stack;
        chain.push_back(box.name);
        if (chain.size() > kMaxDepth)
          throw DiagramError(b.where, "boxes nested more than " + std::to_string(kMaxDepth) +
                                          " deep (" + chain.front() + " → … → " + inner.name + ")");
        for (const auto& s : chain)
          if (s == inner.name)
            throw DiagramError(b.where, "box '" + inner.name + "' contains itself (" +
                                            Join(chain, " → ") + " → " + inner.name + ")");
        auto& child = scopes_.emplace_back(&globals_);
        std::vector<std::string> known;
        for (const ParamDef& p : inner.params) {
          child.Define(p.name, p.value, p.where);
          known.push_back(p.name);
        }
        for (const auto& [name, p] : given) {
          if (std::find(known.begin(), known.end(), name) == known.end())
            throw DiagramError(
                p.where.line || !p.where.setting.empty() ? p.where : b.where,
                "box '" + inner.name + "' has no parameter '" + name + "'" + Suggest(name, known));
          child.Define(name, p.value, p.where, &scope);
          MarkSetUsed(name);
        }
        CheckRanges(inner, path, b, given, child);
        for (const PortDef& in : inner.inputs) AddNode(path + "." + in.name, {NodeKind::BoxIn});
        for (const PortDef& out : inner.outputs) AddNode(path + "." + out.name, {NodeKind::BoxOut});
        for (const PortDef& o : inner.opticals)
          box_light_[path + "." + o.name] = {&inner, &o, path};
        instance_ports_[path] = {&inner, nullptr};
        model_.box_types[path] = inner.name;
        Expand(inner, path + ".", child, chain, own);
      } else {
        std::vector<std::string> all = primitives_.Names();
        for (const auto& [name, def] : diagram_.boxes) all.push_back(name);
        const std::string file = LibraryFileOfBox(b.type);
        throw DiagramError(
            b.where, file.empty() ? "unknown block type '" + b.type + "'" + Suggest(b.type, all)
                                  : "'" + b.type + "': " + NotIncluded(file));
      }
    }
    for (const ConnectDef& c : box.connects) Connect(box, prefix, c);
    for (const ProbeDef& p : box.probes) {
      if (!p.name.empty() && IsWildcard(p.signal))
        throw DiagramError(
            p.where,
            "a wildcard probe is named by the paths it matches: drop name=\"" + p.name + "\"");
      ProbeRequest r{p.name.empty() ? "" : prefix + p.name, prefix, p.signal, 1, p.where};
      const bool filtered = !p.decimate.empty();
      const double every = scope.Number(filtered ? p.decimate : p.every, p.where);
      if (!(every >= 1) || every != std::floor(every) || every > kMaxSteps)
        throw DiagramError(p.where, std::string(filtered ? "decimate" : "every") +
                                        " must be a whole number of steps from 1 to 2^62");
      if (filtered && every > kMaxDecimation)
        throw DiagramError(p.where, fmt::format("decimate must be at most {} (the anti-aliasing "
                                                "filter's corner would be below its rounding); "
                                                "for longer intervals give every=\"N\"",
                                                kMaxDecimation));
      r.every = static_cast<long>(every);
      r.filtered = filtered && every > 1;
      probe_requests_.push_back(r);
    }
  }

  void AddPrimitive(const PrimitiveType& info, const BlockDef& b, const std::string& path,
                    const ParamScope& scope, const std::map<std::string, ParamDef>& given,
                    long period) {
    std::vector<std::string> known;
    for (const ParamSpec& s : info.params) known.push_back(s.name);
    for (const auto& [name, p] : given)
      if (std::find(known.begin(), known.end(), name) == known.end())
        throw DiagramError(
            p.where.line || !p.where.file.empty() || !p.where.setting.empty() ? p.where : b.where,
            "'" + b.type + "' has no parameter '" + name + "'" + Suggest(name, known));
    Params params(&scope, b.where);
    for (const ParamSpec& s : info.params) {
      Params::Value v;
      v.kind = s.kind;
      auto it = given.find(s.name);
      std::string raw = s.default_value;
      v.where = b.where;
      if (it != given.end()) {
        raw = it->second.value;
        v.given = true;
        v.where = it->second.where;
        MarkSetUsed(s.name);
      } else if (s.required) {
        throw DiagramError(b.where, "block '" + path + "' (" + b.type + ") needs parameter '" +
                                        s.name + "'" + (s.doc.empty() ? "" : ": " + s.doc));
      }
      if (v.given || !raw.empty()) {
        switch (s.kind) {
          case ParamKind::Number:
          case ParamKind::Integer:
            v.number = scope.Number(raw, v.where);
            break;
          case ParamKind::Text: {
            const ParamScope::Resolved r = scope.Resolve(raw, v.where);
            v.text = r.text;
            v.text_scope = r.scope;
            v.where = r.where;
          } break;
          case ParamKind::Matrix:
            v.matrix = scope.Matrix(raw, v.where);
            break;
        }
        const std::string refused = s.kind == ParamKind::Text     ? s.Refuses(v.text)
                                    : s.kind == ParamKind::Matrix ? std::string()
                                                                  : s.Refuses(v.number);
        if (!refused.empty())
          throw DiagramError(v.where,
                             "block '" + path + "' (" + b.type + "): " + s.name + " " + refused);
      }
      params.Set(s.name, std::move(v));
    }
    BuildContext ctx = context_;
    ctx.dir = b.dir;
    ctx.rate = model_.rate / period;
    ctx.steps = (model_.steps + period - 1) / period;
    std::unique_ptr<const Block> block;
    try {
      block = info.build(params, ctx);
    } catch (const ParamError& e) {
      throw DiagramError(params.Where(e.param()),
                         "block '" + path + "' (" + b.type + "): " + e.what());
    }
    const int index = static_cast<int>(model_.blocks.size());
    for (size_t i = 0; i < block->outputs().size(); ++i)
      AddNode(path + "." + block->outputs()[i].name,
              {NodeKind::PrimOut, index, static_cast<int>(i)});
    for (size_t i = 0; i < block->inputs().size(); ++i)
      AddNode(path + "." + block->inputs()[i].name, {NodeKind::PrimIn, index, static_cast<int>(i)});
    FlatBlock fb;
    fb.path = path;
    fb.type = b.type;
    fb.where = b.where;
    fb.period = period;
    fb.drivers.assign(block->inputs().size(), SignalRef{});
    fb.driver_where.assign(block->inputs().size(), SourceLocation{});
    fb.digest = b.type + "\n" + params.Digest();
    fb.block = std::move(block);
    instance_ports_[path] = {nullptr, fb.block.get()};
    model_.blocks.push_back(std::move(fb));
  }

  void AddNode(const std::string& name, Node n) { nodes_[name] = n; }

  // Checks one end of a connect and returns its node name.
  std::string Endpoint(const BoxDef& box, const std::string& prefix, const std::string& text,
                       bool is_from, const SourceLocation& where) {
    const std::string role = is_from ? "from" : "to";
    const auto dot = text.find('.');
    if (dot == std::string::npos) {
      const auto& ports = is_from ? box.inputs : box.outputs;
      for (const PortDef& p : ports)
        if (p.name == text) return prefix + text;
      if (prefix.empty())
        throw DiagramError(where, role + "=\"" + text + "\" needs the form BLOCK.PORT");
      std::vector<std::string> names;
      for (const PortDef& p : ports) names.push_back(p.name);
      throw DiagramError(where, "box '" + box.name + "' has no " +
                                    (is_from ? "input '" : "output '") + text + "'" +
                                    Suggest(text, names));
    }
    const std::string block = text.substr(0, dot), port = text.substr(dot + 1);
    auto inst = instance_ports_.find(prefix + block);
    bool direct_child = false;
    for (const BlockDef& b : box.blocks) direct_child |= b.name == block;
    if (!direct_child || inst == instance_ports_.end()) {
      std::vector<std::string> names;
      for (const BlockDef& b : box.blocks) names.push_back(b.name);
      throw DiagramError(
          where, "no block '" + block + "' in " +
                     (prefix.empty() ? std::string("the diagram") : "box '" + box.name + "'") +
                     Suggest(block, names));
    }
    std::vector<std::string> wanted;
    if (inst->second.box) {
      for (const PortDef& p : is_from ? inst->second.box->outputs : inst->second.box->inputs)
        wanted.push_back(p.name);
    } else {
      for (const PortSpec& p :
           is_from ? inst->second.block->outputs() : inst->second.block->inputs())
        wanted.push_back(p.name);
    }
    if (std::find(wanted.begin(), wanted.end(), port) == wanted.end()) {
      const std::string what = is_from ? "output" : "input";
      throw DiagramError(where, "block '" + block + "' has no " + what + " '" + port + "' (" +
                                    what + "s: " + (wanted.empty() ? "none" : Join(wanted)) + ")" +
                                    Suggest(port, wanted));
    }
    return prefix + text;
  }

  // What an end of a connect in this box names, if it is optical: a
  // primitive's optical port ("block.port"), an optical port of a box
  // instance ("instance.port", seen from outside), or one of this box's own
  // ("port", seen from inside). A box's port is the node "PATH.port" either
  // way, so that its inside and outside joins meet there.
  std::optional<LightEnd> OpticalEnd(const BoxDef& box, const std::string& prefix,
                                     const std::string& text) const {
    const auto dot = text.find('.');
    if (dot == std::string::npos) {
      for (const PortDef& o : box.opticals)
        if (o.name == text) return LightEnd{prefix + text, -1, -1, true, text};
      return std::nullopt;
    }
    const std::string block = text.substr(0, dot), port = text.substr(dot + 1);
    bool direct_child = false;
    for (const BlockDef& b : box.blocks) direct_child |= b.name == block;
    auto inst = instance_ports_.find(prefix + block);
    if (!direct_child || inst == instance_ports_.end()) return std::nullopt;
    if (inst->second.box) {
      for (const PortDef& o : inst->second.box->opticals)
        if (o.name == port) return LightEnd{prefix + text, -1, -1, false, text};
      return std::nullopt;
    }
    const auto& ports = inst->second.block->signature().optical;
    const auto at = std::find(ports.begin(), ports.end(), port);
    if (at == ports.end()) return std::nullopt;
    return LightEnd{prefix + text, model_.FindBlock(prefix + block),
                    static_cast<int>(at - ports.begin()), false, text};
  }

  // A connection between two optical ends carries light both ways; the
  // links between components are made once the whole hierarchy is known
  // (JoinLight), through the box ports on the way.
  bool ConnectLight(const BoxDef& box, const std::string& prefix, const ConnectDef& c) {
    const auto a = OpticalEnd(box, prefix, c.from), b = OpticalEnd(box, prefix, c.to);
    if (!a && !b) return false;
    if (!a || !b)
      throw DiagramError(c.where, "'" + (a ? c.from : c.to) + "' is an optical port and '" +
                                      (a ? c.to : c.from) +
                                      "' is not: light connects only to another optical port");
    if (a->node == b->node) throw DiagramError(c.where, "'" + c.from + "' is connected to itself");
    for (const LightEnd& end : {*a, *b}) {
      auto& side = light_joins_[end.node][end.inside ? 1 : 0];
      if (side.other)
        throw DiagramError(c.where, "optical port '" + end.text +
                                        "' is connected twice (first at line " +
                                        std::to_string(side.where.line) + ")");
    }
    light_joins_[a->node][a->inside ? 1 : 0] = {std::make_shared<LightEnd>(*b), c.where};
    light_joins_[b->node][b->inside ? 1 : 0] = {std::make_shared<LightEnd>(*a), c.where};
    for (const LightEnd& end : {*a, *b})
      if (end.block >= 0) light_ports_[end.node] = {end.block, end.port};
    return true;
  }

  // The links between components: each component's port followed through
  // the box ports its light passes (in at one side, out at the other) to the
  // component at the far end. A box port joined outside but to nothing
  // inside is an error at its declaration; light that leaves through a box
  // port joined to nothing outside leaves the network there, as it does at
  // a component's open port.
  void JoinLight() {
    for (const auto& [node, at] : box_light_)
      if (light_joins_.count(node) && !light_joins_[node][1].other)
        throw DiagramError(at.port->where, "optical port '" + at.port->name + "' of box '" +
                                               at.box->name + "' (instance '" + at.instance +
                                               "') is joined to nothing inside");
    std::set<std::pair<std::string, std::string>> made;
    for (const auto& [node, ends] : light_ports_) {
      const auto joined = light_joins_.find(node);
      if (joined == light_joins_.end() || !joined->second[0].other) continue;
      SourceLocation where = joined->second[0].where;
      LightEnd far = *joined->second[0].other;
      for (size_t hops = 0; far.block < 0; ++hops) {
        // Through box port far.node: out at the side it was not reached by.
        const auto& sides = light_joins_[far.node];
        const int other_side = far.inside ? 0 : 1;
        if (!sides[other_side].other || hops > light_joins_.size()) {
          if (!sides[other_side].other && other_side == 1)
            throw DiagramError(box_light_.at(far.node).port->where,
                               "optical port '" + box_light_.at(far.node).port->name +
                                   "' of box '" + box_light_.at(far.node).box->name +
                                   "' is joined to nothing inside");
          far.block = -2;  // leaves the network: an open port
          break;
        }
        where = sides[other_side].where;
        far = *sides[other_side].other;
      }
      if (far.block == -2) continue;
      if (far.node == node)
        throw DiagramError(where, "'" + node + "' is joined to itself through box ports");
      if (!made.insert(std::minmax(node, far.node)).second) continue;
      links_.push_back({ends.first, ends.second, far.block, far.port, where});
    }
  }

  void Connect(const BoxDef& box, const std::string& prefix, const ConnectDef& c) {
    if (ConnectLight(box, prefix, c)) return;
    const std::string from = Endpoint(box, prefix, c.from, true, c.where);
    const std::string to = Endpoint(box, prefix, c.to, false, c.where);
    auto it = drivers_.find(to);
    if (it != drivers_.end())
      throw DiagramError(c.where, "'" + c.to + "' is driven twice (first at line " +
                                      std::to_string(it->second.where.line) + ")");
    drivers_[to] = {from, c.where};
  }

  // Follows a node back to the primitive output that drives it, noting the
  // box ports it passes through.
  SignalRef Trace(const std::string& start, SourceLocation* where,
                  std::vector<std::string>* via = nullptr) {
    std::string node = start;
    std::vector<std::string> path;
    std::set<std::string> seen;
    while (true) {
      const Node& n = nodes_.at(node);
      if (n.kind == NodeKind::PrimOut) return {n.block, n.port};
      if (via && n.kind == NodeKind::BoxIn) via->push_back(node);
      auto it = drivers_.find(node);
      if (it == drivers_.end()) return {};
      if (where && where->line == 0) *where = it->second.where;
      if (!seen.insert(node).second) {
        // Connections through box ports that come back to where they
        // started, with no block on the way: nothing drives them.
        // Listed in the direction of the flow, each node drives the next;
        // reported at the outermost connection on the loop.
        std::string loop = node;
        const auto first = std::find(path.begin(), path.end(), node);
        for (auto p = path.end(); p != first;) loop += " → " + *--p;
        // The box a connection is written in: a box output is driven from
        // inside its box, anything else from the box around its block.
        auto depth_of = [&](const std::string& driven) {
          const long dots = std::count(driven.begin(), driven.end(), '.');
          return nodes_.at(driven).kind == NodeKind::BoxOut ? dots : dots - 1;
        };
        SourceLocation at = it->second.where;
        long depth = depth_of(node);
        for (auto p = first; p != path.end(); ++p)
          if (depth_of(*p) < depth) depth = depth_of(*p), at = drivers_.at(*p).where;
        throw DiagramError(at,
                           "a loop of connections through box ports with no block on it: " + loop);
      }
      path.push_back(node);
      node = it->second.node;
    }
  }

  void Wire() {
    // An input left unconnected in a box's definition is one warning, with
    // the count of the other instances where it is the same, not one line
    // per instance: (file, line, block name, input) → {the warning, the
    // other paths}. The block's own name keeps apart two blocks written on
    // one line.
    std::map<std::tuple<std::string, int, std::string, std::string>,
             std::pair<size_t, std::vector<std::string>>>
        unconnected;
    for (auto& fb : model_.blocks) {
      for (size_t i = 0; i < fb.drivers.size(); ++i) {
        const std::string node = fb.path + "." + fb.block->inputs()[i].name;
        SourceLocation where;
        std::vector<std::string> via;
        fb.drivers[i] = Trace(node, &where, &via);
        for (const std::string& box_input : via)
          model_.box_inputs[box_input].push_back(
              {static_cast<int>(&fb - model_.blocks.data()), static_cast<int>(i)});
        fb.driver_where[i] = where;
        if (fb.drivers[i].connected() || fb.block->inputs()[i].optional) continue;
        auto [it, fresh] = unconnected.try_emplace(
            {fb.where.file, fb.where.line, fb.path.substr(fb.path.rfind('.') + 1),
             fb.block->inputs()[i].name},
            model_.warnings.size(), std::vector<std::string>{});
        if (fresh)
          model_.warnings.push_back(
              {fb.where, "input '" + node + "' is not connected; it reads 0"});
        else
          it->second.second.push_back(node);
      }
    }
    for (const auto& [key, group] : unconnected) {
      const auto& [index, others] = group;
      if (others.empty()) continue;
      std::string& w = model_.warnings[index].message;
      w += fmt::format(" (the same in {} other instance{}: '{}'", others.size(),
                       others.size() == 1 ? "" : "s", others[0]);
      if (others.size() > 1) w += fmt::format(", '{}'", others[1]);
      w += others.size() > 2 ? ", …)" : ")";
    }
    CheckRates();
    for (const auto& [name, n] : nodes_)
      if (n.kind == NodeKind::BoxOut) model_.box_outputs[name] = Trace(name, nullptr);
    std::set<std::string> names;
    for (const ProbeRequest& r : probe_requests_) {
      std::vector<Probe> found;
      try {
        found = model_.MatchProbes(r.signal, r.prefix, r.name);
      } catch (const std::invalid_argument& e) {
        throw DiagramError(r.where, e.what());
      }
      for (Probe& p : found) {
        if (!names.insert(p.name).second)
          throw DiagramError(r.where, "duplicate probe name '" + p.name + "'");
        p.every = r.every;
        p.filtered = r.filtered;
        p.where = r.where;
        model_.probes.push_back(std::move(p));
      }
    }
  }

  // Between rates: an Upsample must read the rate it upsamples from; a
  // Decimate's readers should run at the rate it decimates to; a signal
  // read at a slower rate than it is made, without a Decimate between, is
  // sampled with whatever lies above the slow Nyquist frequency (a warning).
  void CheckRates() {
    auto hz = [&](long period) { return fmt::format("{:g} Hz", model_.rate / period); };
    for (const FlatBlock& fb : model_.blocks) {
      const Signature& sig = fb.block->signature();
      for (size_t i = 0; i < fb.drivers.size(); ++i) {
        const SignalRef d = fb.drivers[i];
        if (!d.connected()) continue;
        const FlatBlock& from = model_.blocks[d.block];
        if (sig.upsamples > 0 && from.period != fb.period * sig.upsamples)
          throw DiagramError(
              fb.where, fmt::format("Upsample '{}' (factor {}) runs at {}: it reads "
                                    "a signal at {}, but '{}' runs at {}",
                                    fb.path, sig.upsamples, hz(fb.period),
                                    hz(fb.period * sig.upsamples), from.path, hz(from.period)));
        const long decimates = from.block->signature().decimates;
        if (decimates > 0 && fb.period != from.period * decimates)
          model_.warnings.push_back(
              {fb.where,
               fmt::format("'{}' at {} reads Decimate '{}', which decimates to {}", fb.path,
                           hz(fb.period), from.path, hz(from.period * decimates))});
        if (fb.period > from.period && decimates == 0 && !ConstantValue(*from.block))
          model_.warnings.push_back(
              {fb.where, fmt::format("'{}' at {} samples '{}.{}' made at {} without an "
                                     "anti-alias filter (a Decimate) between them",
                                     fb.path, hz(fb.period), from.path,
                                     from.block->outputs()[d.port].name, hz(from.period))});
      }
    }
  }

  struct InstancePorts {
    const BoxDef* box;
    const Block* block;
  };
  struct ProbeRequest {
    std::string name, prefix, signal;
    long every;
    SourceLocation where;
    bool filtered = false;
  };

  const Diagram& diagram_;
  const Catalogue& primitives_;
  const ModelOptions& options_;
  Model& model_;
  ParamScope globals_;
  std::deque<ParamScope> scopes_;
  std::deque<BlockDef> selected_;  // blocks whose type a parameter chose (type="{name}")
  BuildContext context_;
  std::map<std::string, Node> nodes_;
  std::map<std::string, Driver> drivers_;
  std::map<std::string, InstancePorts> instance_ports_;
  std::vector<ProbeRequest> probe_requests_;
  std::vector<OpticalLink> links_;
  // Light, as the connects join it: each optical node (a component's port,
  // a box's port) with what it is joined to outside [0] and, for a box's
  // port, inside [1].
  struct LightJoin {
    std::shared_ptr<LightEnd> other;
    SourceLocation where;
  };
  std::map<std::string, std::array<LightJoin, 2>> light_joins_;
  std::map<std::string, std::pair<int, int>> light_ports_;  // component ports: (block, port)
  struct BoxLight {
    const BoxDef* box;
    const PortDef* port;
    std::string instance;
  };
  std::map<std::string, BoxLight> box_light_;  // every box instance's optical ports
  std::map<std::string, std::string> pending_sets_;
  std::set<std::string> used_sets_;
};

}  // namespace

FlatBlock::FlatBlock(const FlatBlock& other)
    : path(other.path),
      type(other.type),
      block(other.block ? other.block->Clone() : nullptr),
      where(other.where),
      period(other.period),
      drivers(other.drivers),
      driver_where(other.driver_where),
      digest(other.digest) {}

std::vector<bool> EventTargets(const Model& m) {
  std::vector<bool> out(m.blocks.size(), false);
  if (m.events.empty()) return out;
  std::set<std::pair<std::string, std::string>> changed;
  for (const Event& e : m.events)
    for (const auto& [path, index] : e.changed) changed.insert({path, e.model->blocks[index].type});
  for (size_t b = 0; b < m.blocks.size(); ++b)
    out[b] = changed.count({m.blocks[b].path, m.blocks[b].type}) > 0;
  return out;
}

std::string JoinedDigest(const std::vector<const FlatBlock*>& members) {
  std::string out;
  for (const FlatBlock* m : members) {
    if (m->digest.empty()) return "";
    out += m->path + "\n" + m->digest;
  }
  return out;
}

int Model::FindBlock(const std::string& path) const {
  for (size_t i = 0; i < blocks.size(); ++i)
    if (blocks[i].path == path) return static_cast<int>(i);
  return -1;
}

namespace {

// The block whose path and one of whose port names make `dotted`: "a.b.x"
// is port "x" of block "a.b", or port "b.x" of a block "a" that stands for
// several (a continuous group, engine/model/Continuous.h; a fused block).
template <class Ports, class Make>
auto FindPort(const std::vector<FlatBlock>& blocks, const std::string& dotted, Ports ports,
              Make make) -> decltype(make(0, 0)) {
  for (size_t b = 0; b < blocks.size(); ++b) {
    const std::string& path = blocks[b].path;
    if (!path.empty() && (dotted.size() <= path.size() + 1 ||
                          dotted.compare(0, path.size(), path) != 0 || dotted[path.size()] != '.'))
      continue;
    const std::string port = path.empty() ? dotted : dotted.substr(path.size() + 1);
    const auto& list = ports(*blocks[b].block);
    for (size_t i = 0; i < list.size(); ++i)
      if (list[i].name == port) return make(static_cast<int>(b), static_cast<int>(i));
  }
  return std::nullopt;
}

}  // namespace

std::optional<SignalRef> Model::FindOutput(const std::string& dotted) const {
  return FindPort(
      blocks, dotted, [](const Block& b) -> const std::vector<PortSpec>& { return b.outputs(); },
      [](int b, int i) {
        return std::optional<SignalRef>(SignalRef{b, i});
      });
}

std::optional<std::pair<int, int>> Model::FindInput(const std::string& dotted) const {
  return FindPort(
      blocks, dotted, [](const Block& b) -> const std::vector<PortSpec>& { return b.inputs(); },
      [](int b, int i) { return std::optional<std::pair<int, int>>(std::make_pair(b, i)); });
}

std::vector<std::pair<int, int>> Model::FindInputs(const std::string& dotted) const {
  if (auto one = FindInput(dotted)) return {*one};
  auto it = box_inputs.find(dotted);
  return it == box_inputs.end() ? std::vector<std::pair<int, int>>{} : it->second;
}

std::optional<SignalRef> Model::FindAnyOutput(const std::string& dotted) const {
  if (auto one = FindOutput(dotted)) return one;
  auto it = box_outputs.find(dotted);
  if (it == box_outputs.end() || !it->second.connected()) return std::nullopt;
  return it->second;
}

std::string Model::SignalName(SignalRef s) const {
  if (!s.connected()) return "(unconnected)";
  // A block made at load time may sit at the top level: no path of its own.
  const std::string& path = blocks[s.block].path;
  return (path.empty() ? "" : path + ".") + blocks[s.block].block->outputs()[s.port].name;
}

std::string Model::ProbeUnit(const Probe& p) const {
  if (!p.channel.empty()) return p.unit;
  return p.is_state() ? "" : blocks[p.signal.block].block->outputs()[p.signal.port].unit;
}

std::string Model::ProbeTarget(const Probe& p) const {
  if (!p.channel.empty()) return p.channel;
  if (!p.is_state()) return SignalName(p.signal);
  const std::string& path = blocks[p.signal.block].path;
  return (path.empty() ? "" : path + ".") + blocks[p.signal.block].block->state_names()[p.state];
}

bool MatchesWildcard(const std::string& pattern, const std::string& text) {
  // ok[j]: pattern[0, i) matches text[0, j). One row per pattern character,
  // so the time is |pattern|·|text| whatever the stars.
  const size_t n = text.size();
  std::vector<char> ok(n + 1, 0), next(n + 1);
  ok[0] = 1;
  for (size_t i = 0; i < pattern.size(); ++i) {
    const bool star = pattern[i] == '*';
    const bool across = star && i + 1 < pattern.size() && pattern[i + 1] == '*';
    std::fill(next.begin(), next.end(), 0);
    if (star) {
      // A run of any characters (not '.' unless the star is doubled).
      for (size_t j = 0; j <= n; ++j)
        next[j] = ok[j] || (j > 0 && next[j - 1] && (across || text[j - 1] != '.'));
      if (across) ++i;
    } else {
      for (size_t j = 1; j <= n; ++j)
        next[j] = ok[j - 1] && (pattern[i] == '?' ? text[j - 1] != '.' : pattern[i] == text[j - 1]);
    }
    ok.swap(next);
  }
  return ok[n];
}

std::vector<Probe> Model::MatchProbes(const std::string& pattern, const std::string& prefix,
                                      const std::string& name) const {
  // Everything a probe can record, by its full name.
  std::vector<std::pair<std::string, Probe>> all;
  for (size_t b = 0; b < blocks.size(); ++b) {
    const Block& blk = *blocks[b].block;
    // A block made at load time may sit at the top level (a continuous
    // group of top-level blocks): its ports' names are already full.
    const std::string at = blocks[b].path.empty() ? "" : blocks[b].path + ".";
    for (size_t o = 0; o < blk.outputs().size(); ++o)
      all.push_back({at + blk.outputs()[o].name, Probe{"", {int(b), int(o)}, -1, 1, {}, {}, {}}});
    for (size_t x = 0; x < blk.state_names().size(); ++x)
      all.push_back({at + blk.state_names()[x], Probe{"", {int(b), -1}, int(x), 1, {}, {}, {}}});
  }
  for (const auto& [port, s] : box_outputs)
    if (s.connected()) all.push_back({port, Probe{"", s, -1, 1, {}, {}, {}}});
  for (const auto& [port, fed] : box_inputs)
    if (!fed.empty() && blocks[fed[0].first].drivers[fed[0].second].connected())
      all.push_back(
          {port, Probe{"", blocks[fed[0].first].drivers[fed[0].second], -1, 1, {}, {}, {}}});
  const std::string full = prefix + pattern;
  std::vector<Probe> found;
  if (IsWildcard(pattern)) {
    std::set<std::string> seen;
    for (auto& [n, p] : all)
      if (n.rfind(prefix, 0) == 0 && MatchesWildcard(full, n) && seen.insert(n).second) {
        p.name = n;
        found.push_back(p);
      }
    if (found.empty())
      throw std::invalid_argument("the probe pattern '" + pattern +
                                  "' matches no signal, port or state");
    std::sort(found.begin(), found.end(),
              [](const Probe& a, const Probe& b) { return a.name < b.name; });
    return found;
  }
  for (auto& [n, p] : all)
    if (n == full) {
      p.name = name.empty() ? full : name;
      return {p};
    }
  if (FindInput(full))
    throw std::invalid_argument("'" + pattern + "' is an input; probe the output that drives it");
  if (box_outputs.count(full) || box_inputs.count(full))
    throw std::invalid_argument("'" + pattern + "' is not driven by any block");
  std::vector<std::string> names;
  for (const auto& [n, p] : all)
    if (n.rfind(prefix, 0) == 0) names.push_back(n.substr(prefix.size()));
  throw std::invalid_argument("probe of a missing signal '" + pattern + "'" +
                              Suggest(pattern, names));
}

namespace {
std::string PortCandidates(const Model& m, bool inputs, const std::string& near) {
  std::vector<std::string> names;
  for (const FlatBlock& fb : m.blocks)
    for (const PortSpec& p : inputs ? fb.block->inputs() : fb.block->outputs())
      names.push_back(fb.path + "." + p.name);
  if (inputs)
    for (const auto& [n, t] : m.box_inputs) names.push_back(n);
  else
    for (const auto& [n, s] : m.box_outputs) names.push_back(n);
  return Suggest(near, names);
}
}  // namespace

void AddProbes(Model& m, const std::vector<std::string>& patterns) {
  for (const std::string& pattern : patterns) {
    std::vector<Probe> found;
    try {
      found = m.MatchProbes(pattern);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(Printable(pattern) + ": " + e.what());
    }
    for (Probe& p : found) {
      for (const Probe& q : m.probes)
        if (q.name == p.name)
          throw std::invalid_argument(Printable(pattern) + ": the diagram already has a probe '" +
                                      p.name + "'");
      m.probes.push_back(std::move(p));
    }
  }
}

std::vector<std::pair<int, int>> RequireInput(const Model& m, const std::string& name) {
  auto input = m.FindInputs(name);
  if (!input.empty()) return input;
  if (m.FindAnyOutput(name))
    throw std::invalid_argument("'" + name + "' is an output; an input port is needed");
  throw std::invalid_argument("no input port '" + name + "'" + PortCandidates(m, true, name));
}

SignalRef RequireOutput(const Model& m, const std::string& name) {
  if (auto out = m.FindAnyOutput(name)) return *out;
  if (!m.FindInputs(name).empty())
    throw std::invalid_argument("'" + name + "' is an input; an output port is needed");
  throw std::invalid_argument("no output port '" + name + "'" + PortCandidates(m, false, name));
}

namespace {

// One event, "NAME=VALUE" at `time` (an expression of the diagram's
// parameters), refused where written if outside the run.
Event ReadEvent(const Model& model, const ParamScope& globals, const std::string& time,
                const std::string& set, const SourceLocation& where) {
  const auto eq = set.find('=');
  // An empty VALUE is a value (a filter module's sections="": all off); the
  // parameter's own reading refuses it where it means nothing.
  if (eq == std::string::npos || eq == 0)
    throw DiagramError(where, "an event sets NAME=VALUE, not '" + set + "'");
  Event e;
  e.time = globals.Number(time, where);
  e.name = set.substr(0, eq);
  e.value = set.substr(eq + 1);
  e.where = where;
  if (!std::isfinite(e.time) || e.time < 0 || e.time >= model.duration)
    throw DiagramError(
        where, fmt::format("the event's time {:g} s is outside the run (0 to {:g} s)", e.time,
                           model.duration));
  if (e.name == "rate" || e.name == "duration")
    throw DiagramError(where, "an event cannot change the " + e.name + " of the run");
  e.step = static_cast<long>(std::ceil(e.time * model.rate - 1e-9));
  if (e.step >= model.steps)
    throw DiagramError(
        where, fmt::format("the event's time {:g} s is after the run's last step (t = {:g} s): "
                           "it would never take effect",
                           e.time, static_cast<double>(model.steps - 1) / model.rate));
  return e;
}

// The model as event `e` leaves it changes values only: the same run, the
// same probes, the same blocks with the same states, ports and rates.
void CheckValuesOnly(const Model& model, const Model& m, const Event& e) {
  const std::string said = "event " + e.name + "=" + e.value;
  if (m.rate != model.rate || m.steps != model.steps)
    throw DiagramError(e.where, said +
                                    " changes the run's rate or duration (a parameter they "
                                    "use); an event may change values only");
  if (m.probes.size() != model.probes.size())
    throw DiagramError(e.where, said + " changes what is probed; an event may change values only");
  for (size_t p = 0; p < m.probes.size(); ++p)
    if (m.probes[p].every != model.probes[p].every)
      throw DiagramError(e.where, said + " changes how often '" + model.probes[p].name +
                                      "' is recorded; an event may change values only");
  if (m.blocks.size() != model.blocks.size())
    throw DiagramError(e.where,
                       said + " changes the diagram's blocks; an event may change values only");
  for (size_t b = 0; b < m.blocks.size(); ++b) {
    const Block& was = *model.blocks[b].block;
    const Block& now = *m.blocks[b].block;
    if (m.blocks[b].path != model.blocks[b].path || m.blocks[b].type != model.blocks[b].type ||
        was.state_names() != now.state_names() || was.signature().words != now.signature().words ||
        was.signature().scratch != now.signature().scratch ||
        was.inputs().size() != now.inputs().size() ||
        was.outputs().size() != now.outputs().size() || was.Size() != now.Size() ||
        was.HasFeedthrough() != now.HasFeedthrough())
      throw DiagramError(e.where, said + " changes the structure of '" + model.blocks[b].path +
                                      "' (its states or ports); an event may change values only");
    if (m.blocks[b].period != model.blocks[b].period)
      throw DiagramError(e.where, said + " changes the rate of '" + model.blocks[b].path +
                                      "'; an event may change values only");
  }
}

// The events of the diagram and of --event, in time order, each with the
// diagram built with every change up to it; refused where written if the
// time is outside the run, the name is not a parameter, or the change
// alters the diagram's structure (its blocks and their states).
void AddEvents(Model& model, const Diagram& diagram, const std::string& file,
               const Catalogue& primitives, const ModelOptions& options) {
  std::vector<Event> events;
  ParamScope globals;
  for (const ParamDef& p : diagram.top.params) {
    auto set = options.sets.find(p.name);
    globals.Define(p.name, set == options.sets.end() ? p.value : set->second, p.where);
  }
  if (!globals.Has("rate")) globals.Define("rate", fmt::format("{:.17g}", model.rate), {});
  for (const EventDef& d : diagram.events)
    events.push_back(ReadEvent(model, globals, d.time, d.set, d.where));
  for (const std::string& text : options.events) {
    const auto colon = text.find(':');
    if (colon == std::string::npos)
      throw DiagramError(AtSetting("event"), "an event is T:NAME=VALUE, not '" + text + "'");
    events.push_back(ReadEvent(model, globals, text.substr(0, colon), text.substr(colon + 1),
                               AtSetting("event " + text)));
  }
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.step < b.step; });
  ModelOptions changed = options;
  changed.events.clear();
  const Model* before = &model;
  for (Event& e : events) {
    changed.sets[e.name] = e.value;
    Diagram plain = diagram;
    plain.events.clear();
    auto m = std::make_shared<Model>();
    m->name = diagram.top.name;
    try {
      Flattener(plain, file, primitives, changed, *m).Run();
    } catch (const DiagramError& err) {
      throw DiagramError(
          e.where,
          "event " + e.name + "=" + e.value + ": " + err.message() +
              (err.where().line ? fmt::format(" (at {}:{})", err.where().file, err.where().line)
                                : std::string()));
    }
    CheckValuesOnly(model, *m, e);
    for (size_t b = 0; b < m->blocks.size(); ++b)
      if (m->blocks[b].digest.empty() || m->blocks[b].digest != before->blocks[b].digest)
        e.changed.push_back({m->blocks[b].path, static_cast<int>(b)});
    e.model = std::move(m);
    before = e.model.get();
  }
  model.events = std::move(events);
}

}  // namespace

Model BuildModel(const Diagram& diagram, const std::string& file, const Catalogue& primitives,
                 const ModelOptions& options) {
  Model model;
  model.name = diagram.top.name;
  Flattener(diagram, file, primitives, options, model).Run();
  if ((!diagram.events.empty() || !options.events.empty()) && model.steps > 0)
    AddEvents(model, diagram, file, primitives, options);
  return model;
}

Model LoadModel(const std::string& file, const Catalogue& primitives, const ModelOptions& options) {
  return BuildModel(LoadDiagram(file), file, primitives, options);
}

}  // namespace e2e
