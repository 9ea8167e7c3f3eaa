// Diagrams built in C++, for code that embeds the engine and for tests: the
// same Diagram the XML loader gives (engine/diagram/Diagram.h), made by
// calls instead of a file, and built into a Model by the same BuildModel.
//
//   DiagramBuilder d("damped");
//   d.Rate(16384).Duration(10);
//   d.Include("suspension.xml");                    // the box library, as <include>
//   d.Add("ground", "WhiteNoise").Set("sigma", 1e-9);
//   d.Add("sus", "SuspensionSOS").Set("g_x", 12);
//   d.Connect("ground.out", "sus.x_sp");
//   d.Probe("x", "sus.x");
//   const Model m = d.Build(StandardPrimitives());
//
// Every element records where it was made: a mistake the model finds (an
// unknown type, a missing port, a bad value) is reported at the C++ file
// and line of the call that made it, as a file's would be at its line.
// Values are text, read as the XML's are (expressions, parameters of the
// diagram, `zpk(…)`); numbers are written with every digit they have.
#pragma once

#include <string>
#include <vector>

#include "engine/core/Catalogue.h"
#include "engine/diagram/Diagram.h"
#include "engine/model/Model.h"

namespace e2e {

class DiagramBuilder {
 public:
  explicit DiagramBuilder(std::string name = "diagram", const char* file = __builtin_FILE(),
                          int line = __builtin_LINE());

  // The block just added, for its parameters: Add(…).Set(…).Set(…).
  class BlockRef {
   public:
    BlockRef& Set(const std::string& param, const std::string& value,
                  const char* file = __builtin_FILE(), int line = __builtin_LINE());
    BlockRef& Set(const std::string& param, double value, const char* file = __builtin_FILE(),
                  int line = __builtin_LINE());
    // rate="…": the block runs at this rate (Hz, an expression).
    BlockRef& Rate(const std::string& hz);

   private:
    friend class DiagramBuilder;
    BlockRef(DiagramBuilder& d, size_t index) : d_(d), index_(index) {}
    DiagramBuilder& d_;
    size_t index_;
  };

  DiagramBuilder& Rate(double hz);
  DiagramBuilder& Duration(double seconds);
  // A parameter of the diagram (what --set changes), with its value.
  DiagramBuilder& Param(const std::string& name, const std::string& value,
                        const char* file = __builtin_FILE(), int line = __builtin_LINE());
  DiagramBuilder& Param(const std::string& name, double value, const char* file = __builtin_FILE(),
                        int line = __builtin_LINE());
  // The boxes of a library file, as <include file="…"/> reads them (a
  // name of boxes/ — "suspension.xml" — or a path).
  DiagramBuilder& Include(const std::string& library, const char* file = __builtin_FILE(),
                          int line = __builtin_LINE());
  BlockRef Add(const std::string& name, const std::string& type,
               const char* file = __builtin_FILE(), int line = __builtin_LINE());
  // "block.port" to "block.port", as <connect>.
  DiagramBuilder& Connect(const std::string& from, const std::string& to,
                          const char* file = __builtin_FILE(), int line = __builtin_LINE());
  DiagramBuilder& Probe(const std::string& name, const std::string& signal, long every = 1,
                        const char* file = __builtin_FILE(), int line = __builtin_LINE());
  // A parameter changed during the run, as <event time="…" set="NAME=VALUE"/>.
  DiagramBuilder& Event(double time, const std::string& set, const char* file = __builtin_FILE(),
                        int line = __builtin_LINE());

  const Diagram& diagram() const { return diagram_; }
  // Flattens, wires, checks and schedules (BuildModel); throws DiagramError
  // at the call that made the element at fault.
  Model Build(const Catalogue& primitives, const ModelOptions& options = {}) const;

 private:
  Diagram diagram_;
  std::string file_;  // where the builder was made: the model's file
};

// Every digit of `v` ("0.1" stays 0.1; 1/3 is written with 17 digits).
std::string ExactText(double v);

}  // namespace e2e
