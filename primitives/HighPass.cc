// HighPass: a first-order high-pass of corner frequency f_c,
// H(s) = s / (s + ω_c), ω_c = 2π·f_c — an AC coupling. Its state x is the
// input low-passed:
//
//   dx/dt = ω_c·(in − x),   out = in − x
//
// and it steps by the exact hold of that over one step T (the input held):
//
//   out_k = in_k − x_k,   x_{k+1} = a·x_k + (1 − a)·in_k,   a = exp(−ω_c·T)
//
// It is continuous: coupled to other continuous blocks, it is part of their
// group (docs/continuous.md), which steps the coupled system exactly.
#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Continuous.h"

namespace e2e {

namespace {

// Constants: a, 1 − a.
class HighPass final : public Bodied<HighPass> {
 public:
  HighPass(double f_c, double rate)
      : Bodied(Signature().In("in").Out("out", "", Through::All).State("x").Linear(),
               {std::exp(-2 * M_PI * f_c / rate), -std::expm1(-2 * M_PI * f_c / rate)}) {
    const double w = 2 * M_PI * f_c;
    form_.a = Eigen::MatrixXd::Constant(1, 1, -w);
    form_.b = Eigen::MatrixXd::Constant(1, 1, w);
    form_.c = Eigen::MatrixXd::Constant(1, 1, -1);
    form_.d = Eigen::MatrixXd::Constant(1, 1, 1);
  }
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, e.in(0) - e.x(0));
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    e.set_x(0, e.k(0) * e.x(0) + e.k(1) * e.in(0));
  }
  const ContinuousForm* Continuous() const override { return &form_; }

 private:
  ContinuousForm form_;
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  const double f_c = p.Number("f_c");
  return std::make_unique<HighPass>(f_c, c.rate);
}

}  // namespace

extern const PrimitiveType kHighPass{
    "HighPass",
    "first-order high-pass s/(s + 2π·f_c), continuous, stepped exactly",
    {Required(Num("f_c", "", "Hz", "the corner frequency").In("(0, inf)"))},
    Build,
    {{"f_c", "1"}}};

}  // namespace e2e
