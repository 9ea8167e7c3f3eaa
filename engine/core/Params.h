// The parameters of one primitive instance, declared by its type and
// evaluated by the loader in the instance's scope.
#pragma once

#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/Error.h"

namespace e2e {

class ParamScope;

enum class ParamKind { Number, Integer, Text, Matrix };

// The values a number may take: "(0, inf)", "[0, 1]", "[1, 64]" — each end
// open or closed, `inf` for none. An open end at ±inf refuses an infinite
// value; NaN lies in no range. The same notation serves primitives'
// declarations and a box's <param … range="…">.
struct ParamRange {
  double lo = 0, hi = 0;
  bool lo_open = false, hi_open = false;
  std::string text;  // as written
  bool Holds(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
};
// Reads a range; nullopt and `why` set if `text` is not one.
std::optional<ParamRange> ParseRange(const std::string& text, std::string* why);

// One parameter of a primitive type, declared once: what the loader checks
// before the type's build sees the value (its kind, its range or allowed
// words), and what `e2esim list`, docs/catalogue.md, the web inspector and
// every front end's errors show.
struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Number;
  std::string default_value;  // empty and `required`: the user must give it
  std::string unit;
  std::string doc;
  bool required = false;
  std::optional<ParamRange> range;   // Number and Integer: the values allowed
  std::vector<std::string> choices;  // Text: the words allowed (empty: any text)

  // Declares the range ("(0, inf)" …); a malformed one is a std::logic_error.
  ParamSpec In(const std::string& range) &&;
  // Declares the words a Text parameter may be.
  ParamSpec OneOf(std::initializer_list<const char*> words) &&;
  // "" if `v` is allowed, else why not ("is -1, outside (0, inf)").
  std::string Refuses(double v) const;
  std::string Refuses(const std::string& word) const;
  // The declared values, for listings: "range (0, inf)", "one of a, b", "".
  std::string Allowed() const;
};

// Declarations, for the parameter lists of primitive types.
ParamSpec Num(std::string name, std::string default_value, std::string unit, std::string doc);
ParamSpec Int(std::string name, std::string default_value, std::string doc);
ParamSpec Text(std::string name, std::string default_value, std::string doc);
ParamSpec MatrixParam(std::string name, std::string doc);
ParamSpec Required(ParamSpec spec);

class Params {
 public:
  struct Value {
    ParamKind kind;
    bool given = false;                      // written by the user (else the default)
    std::string text;                        // the raw text, for Text parameters after substitution
    const ParamScope* text_scope = nullptr;  // where names in that text are read
    double number = 0;
    std::vector<std::vector<double>> matrix;
    SourceLocation where;
  };

  Params(const ParamScope* scope, SourceLocation block) : scope_(scope), block_(std::move(block)) {}
  void Set(const std::string& name, Value v) { values_[name] = std::move(v); }

  double Number(const std::string& name) const;
  long Integer(const std::string& name) const;
  const std::string& Text(const std::string& name) const;
  const std::vector<std::vector<double>>& Matrix(const std::string& name) const;
  bool Given(const std::string& name) const;
  SourceLocation Where(const std::string& name) const;
  // Evaluates an expression that is part of a Text parameter's value (roots,
  // sections, ASD points a primitive parses itself), in the scope where that
  // text was written.
  double Evaluate(const std::string& expr, const std::string& param) const;
  // Every value as evaluated, exactly: two instances whose digests are equal
  // were built from the same values. A text's digest holds the values of
  // the names it uses (a design string's "fc"), which the primitive reads
  // itself.
  std::string Digest() const;

 private:
  const Value& Get(const std::string& name) const;
  const ParamScope* scope_;
  SourceLocation block_;
  std::map<std::string, Value> values_;
};

}  // namespace e2e
