// e2esim list: the primitive catalogue, from the primitives' own declarations.
#include <fmt/format.h>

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
    fmt::print("    {:<14} {:<22} {}{}\n", p.name, "(" + def + ")",
               p.unit.empty() ? "" : "[" + p.unit + "] ", p.doc);
  }
}

}  // namespace

int ListCommand(const std::string& type) {
  if (!type.empty()) {
    const PrimitiveType* info = StandardPrimitives().Find(type);
    if (!info) {
      const std::string near = NearestName(type, StandardPrimitives().Names());
      throw DiagramError({}, "unknown primitive type '" + type + "'" +
                                 (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
    PrintPrimitive(*info);
    return 0;
  }
  for (const PrimitiveType* p : StandardPrimitives().types()) {
    PrintPrimitive(*p);
    fmt::print("\n");
  }
  return 0;
}

}  // namespace e2e
