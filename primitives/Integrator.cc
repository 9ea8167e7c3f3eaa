// Integrator: a discrete-time integrator of its input, y ≈ initial + ∫ in dt.
//
//   method "euler" (forward Euler), no direct feedthrough:
//     out_k = x_k,                     x_{k+1} = x_k + T·in_k
//   method "trapezoid", direct feedthrough:
//     out_k = x_k + (T/2)·in_k,        x_{k+1} = out_k + (T/2)·in_k
//   x_0 = initial, T = 1/rate.
//
// With limit L > 0 the output and the state are both clamped to ±L
// (anti-windup by clamping: the state never runs past the limit, so the
// output leaves it at the first step the input turns back):
//     euler:      out_k = x_k,                  x_{k+1} = clamp(x_k + T·in_k)
//     trapezoid:  out_k = clamp(x_k + T/2·in_k), x_{k+1} = clamp(out_k + T/2·in_k)
// Linear when there is no limit. State: x.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

// Constants: dt, dt/2, limit.
class Integrator final : public Bodied<Integrator> {
 public:
  Integrator(bool trapezoid, double dt, double initial, double limit)
      : Bodied(Signature()
                   .In("in")
                   .Out("out", "", trapezoid ? Through::All : Through::None)
                   .State("x")
                   .Linear(limit == 0),
               {dt, dt / 2, limit}),
        trapezoid_(trapezoid),
        initial_(initial) {}
  void Initialize(const Frame& f) const override { f.x[0] = initial_; }
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, trapezoid_ ? LimitOf(e.x(0) + e.k(1) * e.in(0), e.k(2)) : e.x(0));
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    const auto u = e.in(0);
    e.set_x(0, trapezoid_ ? LimitOf(LimitOf(e.x(0) + e.k(1) * u, e.k(2)) + e.k(1) * u, e.k(2))
                          : LimitOf(e.x(0) + e.k(0) * u, e.k(2)));
  }
  std::vector<long> Structure() const { return {trapezoid_}; }

 private:
  bool trapezoid_;
  double initial_;
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  const std::string& method = p.Text("method");
  const double limit = p.Number("limit");
  const double initial = p.Number("initial");
  if (limit > 0 && std::fabs(initial) > limit)
    throw ParamError("initial",
                     fmt::format("initial = {:g} lies outside the limit ±{:g}", initial, limit));
  return std::make_unique<Integrator>(method == "trapezoid", 1 / c.rate, initial, limit);
}

}  // namespace

extern const PrimitiveType kIntegrator{
    "Integrator",
    "out = initial + ∫ in dt, by forward Euler or the trapezoid rule; optional limit",
    {Text("method", "euler", "euler (no feedthrough) or trapezoid").OneOf({"euler", "trapezoid"}),
     Num("initial", "0", "", "the output at t = 0 (euler; trapezoid adds T/2·in)"),
     Num("limit", "0", "", "output and state clamped to ±limit, anti-windup (0: none)")
         .In("[0, inf)")},
    Build};

}  // namespace e2e
