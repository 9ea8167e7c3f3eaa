// TransferFunction: a continuous transfer function in s.
//
//   input  in,  output out (reads in directly when the function is biproper)
//
//   H(s) = (b_0·s^m + … + b_m) / (a_0·s^n + … + a_n)        num, den
//   H(s) = gain·Π(s − z)/Π(s − p)                            zeros, poles (rad/s)
//
// built as the StateSpace of its controllable canonical form (states x1 …
// xn, the highest derivative last) and stepped as one: alone by its exact
// zero-order hold, coupled to other continuous blocks as part of one
// continuous system (engine/model/Continuous.h). m ≤ n: an improper function
// is refused.
#include <fmt/format.h>

#include <complex>

#include "engine/core/ParamScope.h"
#include "engine/core/Params.h"
#include "primitives/Filter.h"
#include "primitives/StateSpace.h"
#include "primitives/support/FilterDesign.h"

namespace e2e {

namespace {

std::vector<double> Coefficients(const Params& p, const std::string& name) {
  std::vector<double> c;
  for (const std::string& w : SplitWords(p.Text(name))) c.push_back(p.Evaluate(w, name));
  return c;
}

// The real polynomial Π(s − r), descending powers; the roots must come in
// conjugate pairs.
std::vector<double> FromRoots(const std::vector<Complex>& roots, const std::string& name) {
  std::vector<Complex> c{1.0};
  for (const Complex& r : roots) {
    std::vector<Complex> next(c.size() + 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      next[i] += c[i];
      next[i + 1] -= r * c[i];
    }
    c = std::move(next);
  }
  std::vector<double> out;
  double scale = 0;
  for (const Complex& x : c) scale = std::max(scale, std::abs(x));
  for (const Complex& x : c) {
    if (std::abs(x.imag()) > 1e-9 * scale)
      throw ParamError(name, "complex " + name + " must come with their conjugates");
    out.push_back(x.real());
  }
  return out;
}

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  const bool poly = p.Given("num") || p.Given("den");
  const bool roots = p.Given("zeros") || p.Given("poles");
  if (poly == roots)
    throw ParamError(poly ? "zeros" : "den",
                     "give num and den, or zeros, poles and gain (s-plane, rad/s), not both");
  std::vector<double> num, den;
  if (poly) {
    if (!p.Given("den")) throw ParamError("den", "num needs den");
    num = p.Given("num") ? Coefficients(p, "num") : std::vector<double>{1.0};
    den = Coefficients(p, "den");
    if (p.Given("gain")) throw ParamError("gain", "gain goes with zeros and poles; scale num");
  } else {
    num = FromRoots(RootsParam(p, "zeros"), "zeros");
    den = FromRoots(RootsParam(p, "poles"), "poles");
    for (double& x : num) x *= p.Number("gain");
  }
  while (den.size() > 1 && den.front() == 0) den.erase(den.begin());
  while (num.size() > 1 && num.front() == 0) num.erase(num.begin());
  if (den.empty() || den.front() == 0) throw ParamError("den", "den must not be zero");
  for (double x : den)
    if (!std::isfinite(x)) throw ParamError(poly ? "den" : "poles", "coefficients must be finite");
  for (double x : num)
    if (!std::isfinite(x)) throw ParamError(poly ? "num" : "zeros", "coefficients must be finite");
  const int n = static_cast<int>(den.size()) - 1;
  if (static_cast<int>(num.size()) - 1 > n)
    throw ParamError(poly ? "num" : "zeros",
                     fmt::format("the transfer function is improper: the numerator has degree "
                                 "{}, the denominator {}",
                                 num.size() - 1, n));
  if (n > 64) throw ParamError(poly ? "den" : "poles", "a TransferFunction has at most 64 poles");
  // Monic denominator; numerator padded to degree n.
  const double lead = den.front();
  for (double& x : den) x /= lead;
  for (double& x : num) x /= lead;
  num.insert(num.begin(), n + 1 - num.size(), 0.0);
  ContinuousForm f;
  f.a = Eigen::MatrixXd::Zero(n, n);
  f.b = Eigen::MatrixXd::Zero(n, 1);
  f.c = Eigen::MatrixXd::Zero(1, n);
  f.d = Eigen::MatrixXd::Constant(1, 1, num[0]);
  for (int i = 0; i + 1 < n; ++i) f.a(i, i + 1) = 1;
  for (int j = 0; j < n; ++j) {
    f.a(n - 1, j) = -den[n - j];                   // a_n … a_1 on x1 … xn
    f.c(0, j) = num[n - j] - den[n - j] * num[0];  // b_j − a_j·b_0
  }
  if (n > 0) f.b(n - 1, 0) = 1;
  std::vector<std::string> states;
  for (int i = 0; i < n; ++i) states.push_back(fmt::format("x{}", i + 1));
  try {
    return std::make_unique<LinearSystem>(std::move(f), true, c.rate, Eigen::VectorXd::Zero(n),
                                          std::vector<std::string>{"in"},
                                          std::vector<std::string>{"out"}, std::move(states));
  } catch (const std::range_error& e) {
    throw ParamError(poly ? "den" : "poles", std::string("the transfer function: ") + e.what());
  }
}

}  // namespace

extern const PrimitiveType kTransferFunction{
    "TransferFunction",
    "a continuous H(s): num/den in descending powers of s, or zeros/poles/gain in rad/s",
    {Text("num", "", "numerator coefficients, descending powers of s (default 1)"),
     Text("den", "", "denominator coefficients, descending powers of s"),
     Text("zeros", "", "s-plane zeros in rad/s; complex as a+bi with its conjugate"),
     Text("poles", "", "s-plane poles in rad/s, as zeros"),
     Num("gain", "1", "", "H = gain·Π(s − z)/Π(s − p)")},
    Build,
    {{"num", "1"}, {"den", "1 0.6 39.5"}}};

}  // namespace e2e
