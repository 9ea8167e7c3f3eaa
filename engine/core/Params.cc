#include "engine/core/Params.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "engine/core/ParamScope.h"

namespace e2e {

std::optional<ParamRange> ParseRange(const std::string& text, std::string* why) {
  ParamRange r;
  r.text = text;
  const std::string t = Trim(text);
  const size_t comma = t.find(',');
  if (t.size() < 5 || (t.front() != '(' && t.front() != '[') ||
      (t.back() != ')' && t.back() != ']') || comma == std::string::npos ||
      t.find(',', comma + 1) != std::string::npos) {
    *why = "is not a range";
    return std::nullopt;
  }
  r.lo_open = t.front() == '(';
  r.hi_open = t.back() == ')';
  auto end = [](const std::string& side, double* v) {
    const std::string s = Trim(side);
    char* stop = nullptr;
    *v = std::strtod(s.c_str(), &stop);
    return !s.empty() && *stop == '\0' && !std::isnan(*v);
  };
  if (!end(t.substr(1, comma - 1), &r.lo) ||
      !end(t.substr(comma + 1, t.size() - comma - 2), &r.hi)) {
    *why = "has an end that is no number";
    return std::nullopt;
  }
  if (!(r.lo < r.hi || (r.lo == r.hi && !r.lo_open && !r.hi_open))) {
    *why = "holds no value";
    return std::nullopt;
  }
  return r;
}

namespace {

ParamSpec Spec(std::string name, ParamKind kind, std::string def, std::string unit,
               std::string doc) {
  ParamSpec s;
  s.name = std::move(name);
  s.kind = kind;
  s.default_value = std::move(def);
  s.unit = std::move(unit);
  s.doc = std::move(doc);
  return s;
}

}  // namespace

ParamSpec ParamSpec::In(const std::string& text) && {
  if (kind != ParamKind::Number && kind != ParamKind::Integer)
    throw std::logic_error("parameter '" + name + "': a range is for numbers");
  std::string why;
  range = ParseRange(text, &why);
  if (!range) throw std::logic_error("parameter '" + name + "': range \"" + text + "\" " + why);
  return std::move(*this);
}

ParamSpec ParamSpec::OneOf(std::initializer_list<const char*> words) && {
  if (kind != ParamKind::Text)
    throw std::logic_error("parameter '" + name + "': allowed words are for text");
  choices.assign(words.begin(), words.end());
  return std::move(*this);
}

std::string ParamSpec::Refuses(double v) const {
  if (range && !range->Holds(v))
    return fmt::format("is {:.12g}, outside its range {}", v, range->text);
  return {};
}

namespace {

std::string Words(const std::vector<std::string>& words) {
  std::string out;
  for (size_t i = 0; i < words.size(); ++i)
    out += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + ("\"" + words[i] + "\"");
  return out;
}

}  // namespace

std::string ParamSpec::Refuses(const std::string& word) const {
  if (choices.empty()) return {};
  for (const std::string& c : choices)
    if (c == word) return {};
  return "must be " + Words(choices) + ", not \"" + word + "\"";
}

std::string ParamSpec::Allowed() const {
  if (range) return "range " + range->text;
  if (!choices.empty()) return "one of " + Words(choices);
  return {};
}

ParamSpec Num(std::string name, std::string def, std::string unit, std::string doc) {
  return Spec(std::move(name), ParamKind::Number, std::move(def), std::move(unit), std::move(doc));
}
ParamSpec Int(std::string name, std::string def, std::string doc) {
  return Spec(std::move(name), ParamKind::Integer, std::move(def), "", std::move(doc));
}
ParamSpec Text(std::string name, std::string def, std::string doc) {
  return Spec(std::move(name), ParamKind::Text, std::move(def), "", std::move(doc));
}
ParamSpec MatrixParam(std::string name, std::string doc) {
  return Spec(std::move(name), ParamKind::Matrix, "", "", std::move(doc));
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

namespace {

// The values of the names `text` uses that `scope` defines.
std::string NamesUsed(const std::string& text, const ParamScope* scope, const SourceLocation& at) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (!(std::isalpha(static_cast<unsigned char>(c)) || c == '_')) {
      ++i;
      continue;
    }
    size_t j = i;
    while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '_'))
      ++j;
    const std::string name = text.substr(i, j - i);
    i = j;
    if (!scope || !scope->Has(name)) continue;
    try {
      out += fmt::format(" {}={:a}", name, scope->Number(name, at));
    } catch (const DiagramError&) {
      try {
        out += " " + name + "='" + scope->Resolve(name, at).text + "'";
      } catch (const DiagramError&) {
        out += " " + name + "=?";
      }
    }
  }
  return out;
}

}  // namespace

std::string Params::Digest() const {
  std::string out;
  for (const auto& [name, v] : values_) {
    out += name + (v.given ? "=" : "~");
    switch (v.kind) {
      case ParamKind::Number:
      case ParamKind::Integer:
        out += fmt::format("{:a}", v.number);
        break;
      case ParamKind::Text:
        out +=
            "'" + v.text + "'" + NamesUsed(v.text, v.text_scope ? v.text_scope : scope_, v.where);
        break;
      case ParamKind::Matrix:
        for (const auto& row : v.matrix) {
          for (double x : row) out += fmt::format(" {:a}", x);
          out += ";";
        }
        break;
    }
    out += "\n";
  }
  return out;
}

double Params::Evaluate(const std::string& expr, const std::string& param) const {
  auto it = values_.find(param);
  const ParamScope* scope =
      it != values_.end() && it->second.text_scope ? it->second.text_scope : scope_;
  return scope->Number(expr, Where(param));
}

}  // namespace e2e
