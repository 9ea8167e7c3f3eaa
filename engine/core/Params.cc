#include "engine/core/Params.h"

#include <cmath>

#include "engine/core/ParamScope.h"

namespace e2e {

ParamSpec Num(std::string name, std::string def, std::string unit, std::string doc) {
  return {std::move(name), ParamKind::Number, std::move(def),
          std::move(unit), std::move(doc),    false};
}
ParamSpec Int(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamKind::Integer, std::move(def), "", std::move(doc), false};
}
ParamSpec Text(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamKind::Text, std::move(def), "", std::move(doc), false};
}
ParamSpec MatrixParam(std::string name, std::string doc) {
  return {std::move(name), ParamKind::Matrix, "", "", std::move(doc), false};
}
ParamSpec Required(ParamSpec s) {
  s.required = true;
  return s;
}

const Params::Value& Params::Get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end())
    throw ParamError(name, "internal: parameter '" + name + "' not declared");
  return it->second;
}

double Params::Number(const std::string& name) const { return Get(name).number; }

long Params::Integer(const std::string& name) const {
  const double v = Get(name).number;
  if (v != std::floor(v) || std::fabs(v) > 1e15)
    throw ParamError(name, "parameter '" + name + "' must be a whole number");
  return static_cast<long>(v);
}

const std::string& Params::Text(const std::string& name) const { return Get(name).text; }
const std::vector<std::vector<double>>& Params::Matrix(const std::string& name) const {
  return Get(name).matrix;
}
bool Params::Given(const std::string& name) const { return Get(name).given; }

SourceLocation Params::Where(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() || (it->second.where.line == 0 && it->second.where.setting.empty())
             ? block_
             : it->second.where;
}

double Params::Evaluate(const std::string& expr, const std::string& param) const {
  auto it = values_.find(param);
  const ParamScope* scope =
      it != values_.end() && it->second.text_scope ? it->second.text_scope : scope_;
  return scope->Number(expr, Where(param));
}

}  // namespace e2e
