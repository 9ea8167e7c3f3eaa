// The parameters of one primitive instance, declared by its type and
// evaluated by the loader in the instance's scope.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "engine/core/Error.h"

namespace e2e {

class ParamScope;

enum class ParamKind { Number, Integer, Text, Matrix };

struct ParamSpec {
  std::string name;
  ParamKind kind = ParamKind::Number;
  std::string default_value;  // empty and `required`: the user must give it
  std::string unit;
  std::string doc;
  bool required = false;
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

 private:
  const Value& Get(const std::string& name) const;
  const ParamScope* scope_;
  SourceLocation block_;
  std::map<std::string, Value> values_;
};

}  // namespace e2e
