// The catalogue of primitive types. The table itself is in
// primitives/Registry.cc: one explicit, alphabetical list.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/Block.h"
#include "engine/Params.h"

namespace e2e {

struct PrimitiveInfo {
  std::string type;
  std::string summary;
  std::vector<ParamSpec> params;
  std::unique_ptr<Block> (*make)(const Params&, const BuildContext&);
  // Values for required parameters, used to build a sample instance for
  // `e2esim list`; and a note on ports whose number depends on parameters.
  std::vector<std::pair<std::string, std::string>> sample = {};
  std::string ports_note = {};
};

const std::vector<PrimitiveInfo>& Primitives();
const PrimitiveInfo* FindPrimitive(const std::string& type);

// The candidate closest to `word` (edit distance), or "" if none is close.
std::string NearestName(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace e2e
