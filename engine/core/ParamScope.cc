#include "engine/core/ParamScope.h"

#include <muParser.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <memory>
#include <sstream>
#include <unordered_map>

namespace e2e {

namespace {

double* CreateVariable(const mu::char_type*, void* storage) {
  auto* cells = static_cast<std::deque<double>*>(storage);
  cells->push_back(0.0);
  return &cells->back();
}

}  // namespace

bool IsIdentifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> SplitWords(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

void ParamScope::Define(const std::string& name, std::string raw, SourceLocation where,
                        const ParamScope* reads_in) {
  Entry e;
  e.raw = std::move(raw);
  e.where = std::move(where);
  e.reads_in = reads_in ? reads_in : this;
  entries_[name] = std::move(e);
}

const ParamScope::Entry* ParamScope::Find(const std::string& name) const {
  for (const ParamScope* s = this; s; s = s->parent_) {
    auto it = s->entries_.find(name);
    if (it != s->entries_.end()) return &it->second;
  }
  return nullptr;
}

double ParamScope::Value(const std::string& name, const std::string& expr,
                         const SourceLocation& where) const {
  const Entry* e = Find(name);
  if (!e) throw DiagramError(where, "undefined name '" + name + "' in expression '" + expr + "'");
  if (e->cached) return e->value;
  if (e->busy) throw DiagramError(e->where, "parameter '" + name + "' is defined through itself");
  e->busy = true;
  try {
    e->value = e->reads_in->Number(e->raw, e->where);
  } catch (...) {
    e->busy = false;
    throw;
  }
  e->busy = false;
  e->cached = true;
  return e->value;
}

double ParamScope::Number(const std::string& expr, const SourceLocation& where) const {
  const std::string trimmed = Trim(expr);
  if (trimmed.empty()) throw DiagramError(where, "empty value where a number is expected");
  {
    // Most values are plain numbers: no parser needed.
    char* end = nullptr;
    const double v = std::strtod(trimmed.c_str(), &end);
    const bool plain = *end == '\0' && (std::isdigit(static_cast<unsigned char>(trimmed.back())) ||
                                        trimmed.back() == '.');
    if (plain && std::isfinite(v)) return v;
    if (plain) throw DiagramError(where, "the number '" + trimmed + "' is out of range");
  }
  // Parsing costs far more than evaluating, and box instances repeat the
  // same expressions: each distinct text is compiled once per thread. The
  // values of its names are all computed before any is bound, because
  // computing one may evaluate the same text again in another scope.
  struct Compiled {
    std::unique_ptr<mu::Parser> parser;
    std::deque<double> cells;
    std::vector<std::pair<std::string, double*>> vars;
  };
  thread_local std::unordered_map<std::string, std::unique_ptr<Compiled>> cache;
  // Bounded: emptied, when full, by an evaluation that no other evaluation
  // on this thread is waiting on (an outer one holds its entry).
  thread_local int depth = 0;
  constexpr size_t kMaxCached = 4096;
  if (depth == 0 && cache.size() >= kMaxCached) cache.clear();
  struct Depth {
    Depth() { ++depth; }
    ~Depth() { --depth; }
  } nested;
  try {
    auto it = cache.find(expr);
    if (it == cache.end()) {
      auto compiled = std::make_unique<Compiled>();
      compiled->parser = std::make_unique<mu::Parser>();
      compiled->parser->DefineConst("pi", M_PI);
      compiled->parser->SetVarFactory(CreateVariable, &compiled->cells);
      compiled->parser->SetExpr(expr);
      for (const auto& [name, cell] : compiled->parser->GetUsedVar())
        compiled->vars.push_back({name, cell});
      it = cache.emplace(expr, std::move(compiled)).first;
    }
    Compiled& c = *it->second;
    std::vector<double> values;
    for (const auto& [name, cell] : c.vars) values.push_back(Value(name, expr, where));
    for (size_t i = 0; i < values.size(); ++i) *c.vars[i].second = values[i];
    mu::Parser& parser = *c.parser;
    const double v = parser.Eval();
    // muparser reads "1,2" as two results; a value here is one expression.
    if (parser.GetNumResults() != 1)
      throw DiagramError(where, "bad expression '" + expr +
                                    "': one value expected (lists are separated by spaces)");
    if (!std::isfinite(v))
      throw DiagramError(where, "expression '" + expr + "' is not a finite number");
    return v;
  } catch (const mu::Parser::exception_type& e) {
    throw DiagramError(where, "bad expression '" + expr + "': " + e.GetMsg());
  }
}

ParamScope::Resolved ParamScope::Resolve(const std::string& raw,
                                         const SourceLocation& where) const {
  const std::string t = Trim(raw);
  const Entry* e = IsIdentifier(t) ? Find(t) : nullptr;
  if (!e) return {raw, this, where};
  if (e->busy) throw DiagramError(e->where, "parameter '" + t + "' is defined through itself");
  e->busy = true;
  try {
    Resolved r = e->reads_in->Resolve(e->raw, e->where);
    e->busy = false;
    return r;
  } catch (...) {
    e->busy = false;
    throw;
  }
}

std::vector<std::vector<double>> ParamScope::Matrix(const std::string& raw,
                                                    const SourceLocation& where) const {
  const Resolved r = Resolve(raw, where);
  std::vector<std::vector<double>> rows;
  std::stringstream in(r.text);
  for (std::string row; std::getline(in, row, ';');) {
    if (Trim(row).empty()) continue;
    std::vector<double> values;
    for (const std::string& w : SplitWords(row)) values.push_back(r.scope->Number(w, r.where));
    rows.push_back(std::move(values));
  }
  return rows;
}

}  // namespace e2e
