// e2esim list: the primitive catalogue, from the primitives' own
// declarations, and the boxes of the library (boxes/ and E2ESIM_BOX_PATH),
// from their XML.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>

#include "engine/diagram/Diagram.h"
#include "primitives/Registry.h"
#include "tools/cli/Common.h"

namespace e2e {

namespace {

void PrintPrimitive(const PrimitiveType& info) {
  fmt::print("{}\n  {}\n", info.type, info.summary);
  auto show = [&](const PortSpec& p, bool output, const Block& block) {
    std::string s = p.name;
    if (!p.unit.empty()) s += " [" + p.unit + "]";
    if (output && !p.feedthrough()) s += " (no feedthrough)";
    if (output && p.feedthrough() && p.reads.size() < block.inputs().size()) {
      std::string names;
      for (int i : p.reads) names += (names.empty() ? "" : ", ") + block.inputs()[i].name;
      s += " (reads " + names + ")";
    }
    return s;
  };
  if (std::optional<Model> m = SampleInstance(info)) {
    const Block& block = *m->blocks[0].block;
    std::string ins, outs;
    for (const auto& p : block.inputs()) ins += (ins.empty() ? "" : ", ") + show(p, false, block);
    for (const auto& p : block.outputs()) outs += (outs.empty() ? "" : ", ") + show(p, true, block);
    fmt::print("  inputs:  {}\n  outputs: {}\n", ins.empty() ? "—" : ins, outs);
  } else {
    fmt::print("  outputs: out\n");
  }
  if (!info.ports_note.empty()) fmt::print("  ports:   {}\n", info.ports_note);
  if (!info.params.empty()) fmt::print("  parameters:\n");
  for (const ParamSpec& p : info.params) {
    std::string def = p.required
                          ? "required"
                          : (p.default_value.empty() ? "optional" : "default " + p.default_value);
    const std::string allowed = p.Allowed();
    fmt::print("    {:<14} {:<22} {}{}{}\n", p.name, "(" + def + ")",
               p.unit.empty() ? "" : "[" + p.unit + "] ", p.doc,
               allowed.empty() ? "" : (p.doc.empty() ? "" : "; ") + allowed);
  }
}

struct LibraryBox {
  std::string file;  // the library's name, as <include file="…"/> takes it
  std::string path;  // where it is
  std::shared_ptr<BoxDef> box;
};

// Every box of every library file on the box path, in file order (a name
// defined twice: the first, as <include> finds it).
std::vector<LibraryBox> LibraryBoxes() {
  std::vector<LibraryBox> out;
  for (const std::string& dir : BoxPath()) {
    std::error_code ec;
    std::vector<std::filesystem::path> files;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".xml" && it->is_regular_file(ec)) files.push_back(it->path());
    std::sort(files.begin(), files.end());
    for (const auto& file : files) {
      Diagram d;
      try {
        d = LoadDiagramText(
            "<diagram name=\"list\"><include file=\"" + file.string() + "\"/></diagram>",
            (std::filesystem::path(dir) / "list.xml").string());
      } catch (const DiagramError&) {
        continue;  // not a library (or a broken one: `check` on it says why)
      }
      // Its own boxes, in the order they are written (not those it includes).
      std::vector<std::shared_ptr<BoxDef>> own;
      for (const auto& [name, box] : d.boxes)
        if (std::filesystem::path(box->where.file).filename() == file.filename())
          own.push_back(box);
      std::sort(own.begin(), own.end(),
                [](const auto& a, const auto& b) { return a->where.line < b->where.line; });
      for (const auto& box : own) {
        const bool seen = std::any_of(
            out.begin(), out.end(), [&](const LibraryBox& l) { return l.box->name == box->name; });
        if (!seen) out.push_back({file.filename().string(), file.string(), box});
      }
    }
  }
  return out;
}

// The unit of each port of a box, from the primitive ports it stands for
// in an instance of it (empty when the box cannot be built alone).
std::map<std::string, std::string> PortUnits(const LibraryBox& l) {
  std::map<std::string, std::string> units;
  ModelOptions o;
  o.need_duration = false;
  try {
    const std::string text = "<diagram name=\"list\"><include file=\"" + l.path +
                             "\"/><block name=\"b\" type=\"" + l.box->name + "\"/></diagram>";
    const std::string here = (std::filesystem::path(l.path).parent_path() / "list.xml").string();
    const Model m = BuildModel(LoadDiagramText(text, here), here, StandardPrimitives(), o);
    for (const auto& [name, targets] : m.box_inputs)
      if (name.rfind("b.", 0) == 0 && name.find('.', 2) == std::string::npos && !targets.empty())
        units[name.substr(2)] = m.blocks[targets[0].first].block->inputs()[targets[0].second].unit;
    for (const auto& [name, s] : m.box_outputs)
      if (name.rfind("b.", 0) == 0 && name.find('.', 2) == std::string::npos && s.connected())
        units[name.substr(2)] = m.blocks[s.block].block->outputs()[s.port].unit;
  } catch (const std::exception&) {
  }
  return units;
}

void PrintBox(const LibraryBox& l) {
  const BoxDef& b = *l.box;
  fmt::print("{}\n  a box of {} (<include file=\"{}\"/>), {} blocks\n", b.name, l.file, l.file,
             b.blocks.size());
  const auto units = PortUnits(l);
  auto ports = [&](const std::vector<PortDef>& v) {
    std::string s;
    for (const PortDef& p : v) {
      s += (s.empty() ? "" : ", ") + p.name;
      const auto u = units.find(p.name);
      if (u != units.end() && !u->second.empty()) s += " [" + u->second + "]";
    }
    return s.empty() ? std::string("—") : s;
  };
  fmt::print("  inputs:  {}\n  outputs: {}\n", ports(b.inputs), ports(b.outputs));
  if (!b.opticals.empty()) fmt::print("  optical: {}\n", ports(b.opticals));
  if (!b.params.empty()) fmt::print("  parameters:\n");
  for (const ParamDef& p : b.params)
    fmt::print("    {:<14} (default {}){}\n", p.name, p.value,
               p.range ? " range " + p.range->text : "");
}

}  // namespace

int ListCommand(const std::string& type) {
  if (!type.empty()) {
    if (const PrimitiveType* info = StandardPrimitives().Find(type)) {
      PrintPrimitive(*info);
      return 0;
    }
    const std::vector<LibraryBox> boxes = LibraryBoxes();
    for (const LibraryBox& l : boxes)
      if (l.box->name == type) {
        PrintBox(l);
        return 0;
      }
    std::vector<std::string> names = StandardPrimitives().Names();
    for (const LibraryBox& l : boxes) names.push_back(l.box->name);
    const std::string near = NearestName(type, names);
    throw DiagramError({}, "no primitive type or box of the library is named '" + type + "'" +
                               (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  for (const PrimitiveType* p : StandardPrimitives().types()) {
    PrintPrimitive(*p);
    fmt::print("\n");
  }
  fmt::print("Boxes of the library (boxes/ and E2ESIM_BOX_PATH; <include> their file):\n\n");
  for (const LibraryBox& l : LibraryBoxes()) {
    PrintBox(l);
    fmt::print("\n");
  }
  return 0;
}

}  // namespace e2e
