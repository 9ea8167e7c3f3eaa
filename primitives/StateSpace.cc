#include "primitives/StateSpace.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "engine/io/ReadFile.h"

namespace e2e {

namespace {

Signature LinearSignature(const ContinuousForm& f, const std::vector<std::string>& inputs,
                          const std::vector<std::string>& outputs,
                          const std::vector<std::string>& states) {
  Signature s;
  for (const std::string& n : inputs) s.In(n);
  for (int i = 0; i < f.outputs(); ++i) {
    std::vector<int> reads;
    for (int j = 0; j < f.inputs(); ++j)
      if (f.d(i, j) != 0) reads.push_back(j);
    s.Out(outputs[i], "", std::move(reads));
  }
  for (const std::string& n : states) s.State(n);
  return s.Scratch(f.states()).Linear();
}

}  // namespace

LinearSystem::LinearSystem(ContinuousForm form, bool continuous, double rate, Eigen::VectorXd x0,
                           std::vector<std::string> inputs, std::vector<std::string> outputs,
                           std::vector<std::string> states)
    : Bodied(LinearSignature(form, inputs, outputs, states)),
      continuous_(continuous),
      n_(form.states()),
      m_(form.inputs()),
      p_(form.outputs()),
      x0_(std::move(x0)) {
  Eigen::MatrixXd ad = form.a, bd = form.b;
  if (continuous) {
    HeldStep h = ZeroOrderHold(form.a, form.b, 1 / rate, Eigen::VectorXd(), form.c);
    ad = std::move(h.ad);
    bd = std::move(h.bd);
  }
  std::vector<double> k;
  auto rows = [&](const Eigen::MatrixXd& a) {
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index j = 0; j < a.cols(); ++j) k.push_back(a(i, j));
  };
  rows(form.c);
  d_ = static_cast<int>(k.size());
  rows(form.d);
  ad_ = static_cast<int>(k.size());
  rows(ad);
  bd_ = static_cast<int>(k.size());
  rows(bd);
  SetConstants(k);
  for (int i = 0; i < p_; ++i)
    for (int j = 0; j < m_; ++j) reads_.push_back(form.d(i, j) != 0);
  form_ = std::make_shared<ContinuousForm>(std::move(form));
}

void LinearSystem::Initialize(const Frame& f) const {
  Eigen::Map<Eigen::VectorXd>(f.x, x0_.size()) = x0_;
}

std::vector<long> LinearSystem::Structure() const {
  std::vector<long> s = {n_, m_, p_};
  s.insert(s.end(), reads_.begin(), reads_.end());
  return s;
}

std::string LinearSystem::Describe() const {
  return fmt::format("{} states, {} inputs, {} outputs, {}", form_->states(), form_->inputs(),
                     form_->outputs(), continuous_ ? "continuous" : "discrete");
}

void CheckShapes(ContinuousForm& f) {
  const Eigen::Index n = f.a.rows();
  if (f.a.cols() != n)
    throw ParamError("A", fmt::format("A must be square, not {}×{}", f.a.rows(), f.a.cols()));
  const Eigen::Index m = f.b.size() ? f.b.cols() : f.d.cols();
  const Eigen::Index p = f.c.size() ? f.c.rows() : f.d.rows();
  if (f.b.size() == 0) f.b.resize(n, m);
  if (f.c.size() == 0) f.c.resize(p, n);
  if (f.b.rows() != n)
    throw ParamError("B", fmt::format("B has {} rows; it needs one per state, {} (A is {}×{})",
                                      f.b.rows(), n, n, n));
  if (f.c.cols() != n)
    throw ParamError("C",
                     fmt::format("C has {} columns; it needs one per state, {}", f.c.cols(), n));
  if (f.d.size() == 0) f.d = Eigen::MatrixXd::Zero(p, m);
  if (f.d.rows() != p || f.d.cols() != m)
    throw ParamError("D", fmt::format("D is {}×{}; with B's {} inputs and C's {} outputs it must "
                                      "be {}×{}",
                                      f.d.rows(), f.d.cols(), m, p, p, m));
  if (m == 0) throw ParamError("B", "the system has no inputs: give B (or D)");
  if (p == 0) throw ParamError("C", "the system has no outputs: give C (or D)");
  if (m > 256 || p > 256 || n > 512)
    throw ParamError("A", "a StateSpace has at most 512 states, 256 inputs and 256 outputs");
  for (const Eigen::MatrixXd* x : {&f.a, &f.b, &f.c, &f.d})
    if (!x->allFinite()) throw ParamError("A", "the matrices must be finite");
}

namespace {

Eigen::MatrixXd FromRows(const Params& p, const std::string& name) {
  if (!p.Given(name)) return {};
  const auto& rows = p.Matrix(name);
  if (rows.empty() || (rows.size() == 1 && rows[0].empty())) return {};
  Eigen::MatrixXd m(rows.size(), rows[0].size());
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != rows[0].size())
      throw ParamError(name, fmt::format("{}: row 1 has {} entries, row {} has {}", name,
                                         rows[0].size(), i + 1, rows[i].size()));
    for (size_t j = 0; j < rows[i].size(); ++j) m(i, j) = rows[i][j];
  }
  return m;
}

std::vector<std::string> Numbered(const char* stem, Eigen::Index n) {
  std::vector<std::string> names;
  for (Eigen::Index i = 0; i < n; ++i) names.push_back(fmt::format("{}{}", stem, i + 1));
  return names;
}

// A matrix of the JSON that `e2esim linearize` writes: rows of numbers.
Eigen::MatrixXd JsonMatrix(const nlohmann::json& j, const std::string& key,
                           const std::string& where) {
  if (!j.contains(key)) throw ParamError("file", where + ": no \"" + key + "\" in the file");
  const nlohmann::json& rows = j[key];
  if (!rows.is_array()) throw ParamError("file", where + ": \"" + key + "\" is not a list of rows");
  if (rows.empty()) return {};
  const size_t cols = rows[0].is_array() ? rows[0].size() : 0;
  Eigen::MatrixXd m(rows.size(), cols);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (!rows[i].is_array() || rows[i].size() != cols)
      throw ParamError("file", fmt::format("{}: row {} of \"{}\" is not a list of {} numbers",
                                           where, i + 1, key, cols));
    for (size_t k = 0; k < cols; ++k) {
      if (!rows[i][k].is_number())
        throw ParamError("file",
                         fmt::format("{}: \"{}\"[{}][{}] is not a number", where, key, i, k));
      m(i, k) = rows[i][k].get<double>();
      if (!std::isfinite(m(i, k)))
        throw ParamError(
            "file", fmt::format("{}: \"{}\"[{}][{}] is not a finite number", where, key, i, k));
    }
  }
  return m;
}

// The discrete state space of a `linearize` JSON file, at `rate`.
ContinuousForm FromLinearizeFile(const Params& p, const BuildContext& c) {
  for (const char* n : {"A", "B", "C", "D"})
    if (p.Given(n)) throw ParamError(n, std::string("give file or ") + n + ", not both");
  if (p.Given("domain") && p.Text("domain") != "discrete")
    throw ParamError("domain",
                     "a linearize file holds a discrete state space: domain=\"discrete\"");
  const std::string path = c.Resolve(p.Text("file"));
  if (!IsRegularFile(path)) throw ParamError("file", "state-space file '" + path + "' not found");
  std::string text;
  try {
    text = ReadInputFile(path, {});
  } catch (const DiagramError& e) {
    throw ParamError("file", e.what());
  }
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    const size_t at = std::min(e.byte, text.size());
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
    std::string what = e.what();
    if (auto colon = what.rfind(": "); colon != std::string::npos) what = what.substr(colon + 2);
    throw ParamError("file", fmt::format("{}:{}: not JSON: {}", path, line, what));
  } catch (const nlohmann::json::exception& e) {
    // A number beyond a double's range (1e400): "number overflow parsing
    // '1e400'" — found in the text for its line.
    std::string what = e.what();
    long line = 0;
    if (const size_t q = what.find('\''), r = what.rfind('\''); q != std::string::npos && r > q) {
      const std::string number = what.substr(q + 1, r - q - 1);
      if (const size_t at = text.find(number); at != std::string::npos)
        line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(at), '\n');
      what = "the number " + number + " is beyond the range of a double";
    }
    throw ParamError("file", line ? fmt::format("{}:{}: {}", path, line, what)
                                  : fmt::format("{}: {}", path, what));
  }
  if (!j.is_object() || !j.contains("rate") || !j["rate"].is_number())
    throw ParamError("file", path + ": not a file of `e2esim linearize` (no \"rate\")");
  const double rate = j["rate"].get<double>();
  if (!(std::abs(rate - c.rate) <= 1e-9 * c.rate))
    throw ParamError("file", fmt::format("{} is a discrete state space at {:g} Hz; this block "
                                         "runs at {:g} Hz",
                                         path, rate, c.rate));
  ContinuousForm f;
  f.a = JsonMatrix(j, "A", path);
  f.b = JsonMatrix(j, "B", path);
  f.c = JsonMatrix(j, "C", path);
  f.d = JsonMatrix(j, "D", path);
  return f;
}

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  const bool from_file = p.Given("file");
  ContinuousForm f;
  if (from_file) {
    f = FromLinearizeFile(p, c);
  } else {
    f.a = FromRows(p, "A");
    f.b = FromRows(p, "B");
    f.c = FromRows(p, "C");
    f.d = FromRows(p, "D");
  }
  if (f.a.size() == 0) f.a.resize(0, 0);
  CheckShapes(f);
  const std::string domain = from_file ? "discrete" : p.Text("domain");
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(f.states());
  if (p.Given("x0")) {
    const Eigen::MatrixXd given = FromRows(p, "x0");
    if (given.size() != f.states())
      throw ParamError("x0", fmt::format("x0 has {} values; the system has {} states", given.size(),
                                         f.states()));
    for (Eigen::Index i = 0; i < given.size(); ++i) x0(i) = given.data()[i];
  }
  const Eigen::Index m = f.inputs(), o = f.outputs(), n = f.states();
  try {
    return std::make_unique<LinearSystem>(std::move(f), domain == "continuous", c.rate,
                                          std::move(x0), Numbered("in", m), Numbered("out", o),
                                          Numbered("x", n));
  } catch (const std::range_error& e) {
    throw ParamError(p.Given("file") ? "file" : "A", std::string("the system: ") + e.what());
  }
}

}  // namespace

extern const PrimitiveType kStateSpace{
    "StateSpace",
    "dx/dt = A·x + B·u, y = C·x + D·u (or x[k+1] = A·x[k] + B·u[k] when discrete)",
    {MatrixParam("A", "N×N, rows separated by ';' (none: a static gain D)"),
     MatrixParam("B", "N×M"), MatrixParam("C", "P×N"), MatrixParam("D", "P×M (default zeros)"),
     Text("domain", "continuous", "continuous (exact hold of the matrices) or discrete")
         .OneOf({"continuous", "discrete"}),
     MatrixParam("x0", "the initial state, N values (default zeros)"),
     Text("file", "",
          "instead of A, B, C, D: the JSON that `e2esim linearize` writes (discrete, "
          "at its rate)")},
    Build,
    {{"A", "0 1; -39.48 -0.1"}, {"B", "0; 1"}, {"C", "1 0"}},
    "in1 … inM, out1 … outP and states x1 … xN, from the shapes of B, C and A"};

}  // namespace e2e
