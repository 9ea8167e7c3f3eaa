// Named parameters and the expressions that use them.
//
// Every `value` in a diagram is an expression (muparser: numbers, + - * / ^,
// parentheses, pi, sqrt sin cos exp log abs, ...) over the names in scope. A
// box instance has its own ParamScope whose parent is the diagram's; a name is
// looked up in the instance, then in the diagram. Each entry remembers the
// scope its text is to be read in: a box default reads the box's own names, a
// value given at the use site reads the enclosing box's. Values are evaluated
// lazily and once, and a parameter defined through itself (directly or
// through others) is an error.
//
// A value that is just the name of a parameter stands for that parameter:
// for a number, its value (computed in its own scope); for a text (a preset,
// a design string, a matrix), its text, which is then read in the scope
// where that text was written.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/core/Error.h"

namespace e2e {

class ParamScope {
 public:
  explicit ParamScope(const ParamScope* parent = nullptr) : parent_(parent) {}

  // `reads_in` is the scope in which `raw` is evaluated (nullptr: this one).
  void Define(const std::string& name, std::string raw, SourceLocation where,
              const ParamScope* reads_in = nullptr);
  bool Has(const std::string& name) const { return Find(name) != nullptr; }

  double Number(const std::string& expr, const SourceLocation& where) const;

  // A text after following whole-name references: the text, the scope it
  // is to be read in, and where it was written.
  struct Resolved {
    std::string text;
    const ParamScope* scope;
    SourceLocation where;
  };
  Resolved Resolve(const std::string& raw, const SourceLocation& where) const;
  // Rows separated by ';', entries by spaces, each an expression read where
  // the text was written.
  std::vector<std::vector<double>> Matrix(const std::string& raw,
                                          const SourceLocation& where) const;

 private:
  struct Entry {
    std::string raw;
    SourceLocation where;
    const ParamScope* reads_in;
    mutable bool busy = false;
    mutable bool cached = false;
    mutable double value = 0;
  };
  const Entry* Find(const std::string& name) const;
  double Value(const std::string& name, const std::string& expr, const SourceLocation& where) const;

  std::map<std::string, Entry> entries_;
  const ParamScope* parent_;
};

bool IsIdentifier(const std::string& s);
std::string Trim(const std::string& s);
std::vector<std::string> SplitWords(const std::string& s);

}  // namespace e2e
