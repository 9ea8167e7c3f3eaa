// A primitive type, as its own source file declares it once: name, summary,
// parameters (name, kind, default, unit, doc) and how to build an instance,
// whose Signature then declares its ports and states (engine/core/Block.h).
// The loader validates a diagram against these declarations, and
// `e2esim list` and docs/catalogue.md print them.
//
// A Catalogue is the set of types a diagram may use. The engine knows no
// primitive of its own: the caller hands the loader a catalogue (the
// standard one is primitives/Registry.h, an explicit sorted table).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/core/Block.h"
#include "engine/core/Params.h"

namespace e2e {

// What a block needs to know about the run it is built for.
struct BuildContext {
  double rate = 16384;  // Hz
  long steps = 0;       // N = round(duration * rate)
  std::string dir;      // folder of the file that declares the block
  // Where a primitive's warnings go; may be null.
  std::vector<Warning>* warnings = nullptr;

  // A file named by a parameter: as given if absolute, else relative to dir.
  std::string Resolve(const std::string& name) const;
  // A warning about something the user may not have meant, at `where`.
  void Warn(const SourceLocation& where, const std::string& message) const;
};

struct PrimitiveType {
  std::string type;
  std::string summary;
  std::vector<ParamSpec> params;
  // Throws ParamError about one parameter.
  std::unique_ptr<Block> (*build)(const Params&, const BuildContext&);
  // Values for required parameters, to build a sample instance whose ports
  // `e2esim list` prints; and a note on ports whose number depends on
  // parameters.
  std::vector<std::pair<std::string, std::string>> sample = {};
  std::string ports_note = {};
};

class Catalogue {
 public:
  // Throws std::logic_error unless the types are sorted by name, unique.
  explicit Catalogue(std::vector<const PrimitiveType*> types);
  const std::vector<const PrimitiveType*>& types() const { return types_; }
  const PrimitiveType* Find(const std::string& type) const;
  std::vector<std::string> Names() const;

 private:
  std::vector<const PrimitiveType*> types_;
};

// The candidate closest to `word` (edit distance), or "" if none is close.
std::string NearestName(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace e2e
