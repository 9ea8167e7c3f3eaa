#include "primitives/support/Sample.h"

#include "engine/diagram/Diagram.h"
#include "primitives/Registry.h"

namespace e2e {

std::optional<Model> SampleInstance(const PrimitiveType& info) {
  Diagram d;
  d.top.name = "sample";
  BlockDef b;
  b.name = "sample";
  b.type = info.type;
  b.dir = ".";
  for (const auto& [name, value] : info.sample) b.params.push_back({name, value, {}, {}});
  d.top.blocks.push_back(b);
  ModelOptions options;
  options.need_duration = false;
  options.optics = false;
  try {
    return BuildModel(d, "sample", StandardPrimitives(), options);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace e2e
