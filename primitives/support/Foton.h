// Reading CDS filter files as foton writes them:
//
//   # MODULES DARM MICH
//   # SAMPLING RATE 16384
//   # DESIGN   DARM 0 zpk([1],[10],1,"n")   (a line ending in a backslash
//   #          *gain(2)                   continues on the next)
//   DARM 0 21 2 0 0 lowpass 1.5 a1 a2 b1 b2
//                               a1 a2 b1 b2
//
// A coefficient line names the module, the section index 0–9 (FM1–FM10),
// the type, the number of second-order sections, ramp, timeout, the name and
// the gain; then a1 a2 b1 b2 of each section, the first on the same line and
// the others on the lines that follow. Section j is
// (1 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²) and the gain multiplies the
// whole.
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "engine/core/Error.h"
#include "primitives/support/FilterDesign.h"

namespace e2e {

struct FotonSection {
  bool defined = false;
  std::string name;
  double gain = 1;
  // How the real-time module switches the section in and out (the line's
  // type, ramp and timeout fields): type = 10·input + output, input 1 the
  // section's history always running, 2 its history zeroed while it is off;
  // output 1 immediately, 2 a linear ramp over `ramp` samples, 3 when input
  // and output are within `ramp` of each other, 4 at a zero crossing of the
  // input — 3 and 4 at the latest after `timeout` samples.
  int type = 21;
  double ramp = 0, timeout = 0;
  std::vector<std::array<double, 4>> coefficients;  // a1 a2 b1 b2
  std::string design;
  int line = 0;
  Cascade ToCascade() const;
};

struct FotonFile {
  std::string path;
  double rate = 0;  // "# SAMPLING RATE …"; 0: the file gives none
  int rate_line = 0;
  struct Rate {
    double hz;
    int line;
  };
  std::map<std::string, Rate> module_rate;  // "# SAMPLING MODULE …" lines
  std::map<std::string, std::array<FotonSection, 10>> modules;
  std::vector<Warning> warnings;
};

// Throws DiagramError at the file's own line for anything malformed.
FotonFile ReadFoton(const std::string& path);
// The same for a file's text, named `path` in messages.
FotonFile ParseFoton(const std::string& text, const std::string& path);

}  // namespace e2e
