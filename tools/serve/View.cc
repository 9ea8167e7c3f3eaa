#include "tools/serve/View.h"

#include <filesystem>
#include <sstream>

#include "engine/diagram/Diagram.h"
#include "engine/io/ReadFile.h"
#include "engine/io/Series.h"
#include "engine/model/Model.h"
#include "primitives/Registry.h"
#include "primitives/support/Sample.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace e2e {

namespace {

json Where(const SourceLocation& where, const std::string& root) {
  return {{"file", ShownPath(where.file, root)}, {"line", where.line}};
}

// The comment written on a line after an element, as the files of the box
// library and the examples document a parameter: <param …/> <!-- m: … -->.
class LineComments {
 public:
  explicit LineComments(const std::map<std::string, std::string>& unsaved) : unsaved_(unsaved) {}

  std::string At(const SourceLocation& where) {
    auto it = lines_.find(where.file);
    if (it == lines_.end()) {
      std::error_code ec;
      const std::string canonical = fs::weakly_canonical(where.file, ec).string();
      const auto edited = unsaved_.find(canonical);
      std::string text;
      if (edited != unsaved_.end()) {
        text = edited->second;
      } else {
        try {
          text = ReadInputFile(where.file, {});
        } catch (const DiagramError&) {
        }
      }
      std::vector<std::string> lines;
      std::stringstream in(text);
      for (std::string line; std::getline(in, line);) lines.push_back(line);
      it = lines_.emplace(where.file, std::move(lines)).first;
    }
    if (where.line < 1 || where.line > static_cast<int>(it->second.size())) return "";
    const std::string& line = it->second[where.line - 1];
    const std::size_t open = line.rfind("<!--");
    const std::size_t close = open == std::string::npos ? open : line.find("-->", open);
    if (close == std::string::npos || line.find("/>") > open) return "";
    const std::string inner = line.substr(open + 4, close - open - 4);
    const std::size_t a = inner.find_first_not_of(' '), b = inner.find_last_not_of(' ');
    return a == std::string::npos ? "" : inner.substr(a, b - a + 1);
  }

 private:
  const std::map<std::string, std::string>& unsaved_;
  std::map<std::string, std::vector<std::string>> lines_;
};

json ParamsOf(const std::vector<ParamDef>& params, const std::string& root,
              LineComments& comments) {
  json out = json::array();
  for (const ParamDef& p : params)
    out.push_back({{"name", p.name},
                   {"value", p.value},
                   {"line", p.where.line},
                   {"file", ShownPath(p.where.file, root)},
                   {"doc", comments.At(p.where)}});
  return out;
}

json PortNames(const std::vector<PortSpec>& ports) {
  json out = json::array();
  for (const PortSpec& p : ports) out.push_back({{"name", p.name}, {"unit", p.unit}});
  return out;
}

// The ports of a sample instance of `type` (those `e2esim list` prints).
std::pair<json, json> SamplePorts(const PrimitiveType& info) {
  if (std::optional<Model> m = SampleInstance(info)) {
    const Block& block = *m->blocks[0].block;
    return {PortNames(block.inputs()), PortNames(block.outputs())};
  }
  return {json::array(), json::array({{{"name", "out"}, {"unit", ""}}})};
}

// The optical ports of `type` (light both ways; engine/core/Optics.h).
json LightPorts(const PrimitiveType& info) {
  json out = json::array();
  if (std::optional<Model> m = SampleInstance(info))
    for (const std::string& p : m->blocks[0].block->signature().optical) out.push_back(p);
  return out;
}

const ParamDef* Given(const std::vector<ParamDef>& params, const std::string& name) {
  for (const ParamDef& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

// A block's type as the enclosing instance selects it: "{p}" is the value
// of parameter p given on the instance, else the box's default.
std::string Resolved(const std::string& type, const BoxDef* box, const BlockDef* instance) {
  if (type.size() < 3 || type.front() != '{' || type.back() != '}') return type;
  const std::string name = type.substr(1, type.size() - 2);
  if (instance)
    if (const ParamDef* p = Given(instance->params, name)) return p->value;
  if (box)
    if (const ParamDef* p = Given(box->params, name)) return p->value;
  return type;
}

json ErrorJson(const DiagramError& e, const std::string& root) {
  if (!e.where().setting.empty())  // a setting of the run: the page names its field
    return {{"file", ""},
            {"line", 0},
            {"setting", e.where().setting},
            {"message", e.message()},
            {"text", e.where().setting + ": error: " + e.message()}};
  return {{"file", ShownPath(e.where().file, root)},
          {"line", e.where().line},
          {"message", e.message()},
          {"text", ShownPath(e.where().file, root) +
                       (e.where().line > 0 ? ":" + std::to_string(e.where().line) : "") +
                       ": error: " + e.message()}};
}

// A warning at its file and line (shown relative to the folder), or at the
// setting of the run, whose field the page marks.
json WarningJson(const Warning& w, const std::string& root) {
  if (!w.where.setting.empty())
    return {{"file", ""},
            {"line", 0},
            {"setting", w.where.setting},
            {"message", w.message},
            {"text", w.where.setting + ": warning: " + Printable(w.message)}};
  const std::string file = ShownPath(w.where.file, root);
  return {{"file", file},
          {"line", w.where.line},
          {"message", Printable(w.message)},
          {"text", (file.empty() ? "e2esim" : file) +
                       (w.where.line > 0 ? ":" + std::to_string(w.where.line) : "") +
                       ": warning: " + Printable(w.message)}};
}

}  // namespace

std::string ShownPath(const std::string& path, const std::string& root) {
  if (path.empty() || path == "<stdin>") return path;
  std::error_code ec;
  const fs::path canonical = fs::weakly_canonical(path, ec);
  if (ec) return path;
  const std::string c = canonical.string();
  if (c.size() > root.size() && c.compare(0, root.size(), root) == 0 && c[root.size()] == '/')
    return c.substr(root.size() + 1);
  return c;
}

namespace {

// The diagram flattened as check flattens it: the ports each primitive
// really has, check's first error and the warnings, into `view`.
std::map<std::string, const FlatBlock*> Flatten(const Diagram& d, const std::string& file,
                                                const std::string& root,
                                                std::optional<Model>* model, json* view) {
  std::map<std::string, const FlatBlock*> flat;
  ModelOptions options;
  options.need_duration = false;
  try {
    model->emplace(BuildModel(d, file, StandardPrimitives(), options));
    for (const FlatBlock& fb : (*model)->blocks) flat[fb.path] = &fb;
    for (const Warning& w : (*model)->warnings) (*view)["warnings"].push_back(WarningJson(w, root));
  } catch (const DiagramError& e) {
    (*view)["errors"].push_back(ErrorJson(e, root));
  }
  return flat;
}

// The level an instance path leads to, through the boxes it enters.
struct Level {
  const BoxDef* level = nullptr;
  const BoxDef* box = nullptr;         // the box `level` is, below the top
  const BlockDef* instance = nullptr;  // the instance of it
  std::string prefix;                  // "a.b." of the instance path
  json crumbs;
};

Level WalkTo(const Diagram& d, const std::string& at) {
  Level l;
  l.level = &d.top;
  l.crumbs = json::array({{{"name", d.top.name}, {"at", ""}, {"type", "diagram"}}});
  if (at.empty()) return l;
  std::stringstream in(at);
  for (std::string name; std::getline(in, name, '.');) {
    const BlockDef* next = nullptr;
    for (const BlockDef& b : l.level->blocks)
      if (b.name == name) next = &b;
    if (!next)
      throw DiagramError(
          {}, "no block '" + name + "' in " + l.crumbs.back()["name"].get<std::string>());
    const std::string type = Resolved(next->type, l.box, l.instance);
    const auto it = d.boxes.find(type);
    if (it == d.boxes.end()) throw DiagramError({}, "'" + name + "' is not a box instance");
    l.prefix += name + ".";
    l.crumbs.push_back(
        {{"name", name}, {"at", l.prefix.substr(0, l.prefix.size() - 1)}, {"type", type}});
    l.instance = next;
    l.box = it->second.get();
    l.level = l.box;
  }
  return l;
}

json Names(const std::vector<PortDef>& ports) {
  json out = json::array();
  for (const PortDef& p : ports) out.push_back(p.name);
  return out;
}

// One block of the level: its type as resolved, parameters, and ports — a
// box's as it declares them, a primitive's as flattened (or its sample's).
json BlockView(const BlockDef& b, const Diagram& d, const Level& l,
               const std::map<std::string, const FlatBlock*>& flat, const std::string& root,
               LineComments& comments) {
  json jb;
  jb["name"] = b.name;
  jb["type"] = b.type;
  const std::string type = Resolved(b.type, l.box, l.instance);
  jb["resolved"] = type;
  jb["where"] = Where(b.where, root);
  jb["params"] = ParamsOf(b.params, root, comments);
  jb["rate"] = b.rate;
  const auto boxed = d.boxes.find(type);
  if (boxed != d.boxes.end()) {
    const BoxDef& inner = *boxed->second;
    jb["kind"] = "box";
    jb["box_where"] = Where(inner.where, root);
    jb["box_params"] = ParamsOf(inner.params, root, comments);
    jb["inputs"] = json::array();
    for (const PortDef& p : inner.inputs) jb["inputs"].push_back({{"name", p.name}, {"unit", ""}});
    jb["outputs"] = json::array();
    for (const PortDef& p : inner.outputs)
      jb["outputs"].push_back({{"name", p.name}, {"unit", ""}});
    jb["light"] = Names(inner.opticals);
  } else if (const PrimitiveType* info = StandardPrimitives().Find(type)) {
    jb["kind"] = "primitive";
    jb["light"] = LightPorts(*info);
    const auto it = flat.find(l.prefix + b.name);
    if (it != flat.end()) {
      jb["inputs"] = PortNames(it->second->block->inputs());
      jb["outputs"] = PortNames(it->second->block->outputs());
    } else {
      auto [ins, outs] = SamplePorts(*info);
      jb["inputs"] = ins;
      jb["outputs"] = outs;
    }
  } else {
    jb["kind"] = "unknown";
    jb["inputs"] = json::array();
    jb["outputs"] = json::array();
  }
  return jb;
}

}  // namespace

json LevelView(const std::string& file, const std::string& at,
               const std::map<std::string, std::string>& unsaved, const std::string& root) {
  json view;
  view["file"] = ShownPath(file, root);
  view["at"] = at;
  view["errors"] = json::array();
  view["warnings"] = json::array();
  Diagram d;
  try {
    d = LoadDiagram(file, unsaved);
  } catch (const DiagramError& e) {
    view["errors"].push_back(ErrorJson(e, root));
    return view;
  }
  view["rate"] = d.dt.empty() ? d.rate : "1/(" + d.dt + ")";
  view["duration"] = d.duration;
  std::optional<Model> model;
  const std::map<std::string, const FlatBlock*> flat = Flatten(d, file, root, &model, &view);
  const Level l = WalkTo(d, at);
  view["breadcrumb"] = l.crumbs;
  json lv;
  lv["box"] = l.box ? l.box->name : "";
  lv["where"] = Where(l.level->where, root);
  LineComments comments(unsaved);
  lv["params"] = ParamsOf(l.level->params, root, comments);
  lv["inputs"] = Names(l.level->inputs);
  lv["outputs"] = Names(l.level->outputs);
  lv["light"] = Names(l.level->opticals);  // the box's optical ports, seen from inside
  lv["blocks"] = json::array();
  for (const BlockDef& b : l.level->blocks)
    lv["blocks"].push_back(BlockView(b, d, l, flat, root, comments));
  lv["connects"] = json::array();
  for (const ConnectDef& c : l.level->connects)
    lv["connects"].push_back({{"from", c.from}, {"to", c.to}, {"line", c.where.line}});
  lv["probes"] = json::array();
  for (const ProbeDef& p : l.level->probes)
    lv["probes"].push_back(
        {{"name", p.name}, {"signal", p.signal}, {"every", p.every}, {"line", p.where.line}});
  view["level"] = lv;
  // Where each box is written, to place an error inside a box at the
  // instances that hold it.
  json boxes = json::object();
  for (const auto& [name, def] : d.boxes) {
    json inner = json::array();
    for (const BlockDef& b : def->blocks) inner.push_back(Resolved(b.type, def.get(), nullptr));
    boxes[name] = {{"where", Where(def->where, root)}, {"types", inner}};
  }
  view["boxes"] = boxes;
  return view;
}

json CatalogueView() {
  static const json catalogue = [] {
    json out = json::object();
    for (const PrimitiveType* p : StandardPrimitives().types()) {
      json params = json::array();
      for (const ParamSpec& s : p->params)
        params.push_back({{"name", s.name},
                          {"default", s.default_value},
                          {"unit", s.unit},
                          {"doc", s.doc},
                          {"required", s.required},
                          {"allowed", s.Allowed()}});
      auto [ins, outs] = SamplePorts(*p);
      out[p->type] = {{"summary", p->summary},
                      {"params", params},
                      {"inputs", ins},
                      {"outputs", outs},
                      {"ports_note", p->ports_note}};
    }
    return out;
  }();
  return catalogue;
}

}  // namespace e2e
