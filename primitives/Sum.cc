// Sum: out = Σ_j s_j·in_j, s_j = ±1 from `signs` ("+-+": three inputs);
// direct feedthrough, linear.
#include <fmt/format.h>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

Signature SumSignature(size_t n) {
  Signature s;
  for (size_t j = 0; j < n; ++j) s.In(fmt::format("in{}", j + 1));
  return s.Out("out", "", Through::All).Linear();
}

class Sum final : public Bodied<Sum> {
 public:
  explicit Sum(const std::vector<double>& signs)
      : Bodied(SumSignature(signs.size()), signs), n_(static_cast<int>(signs.size())) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    typename E::T s{};
    for (int j = 0; j < n_; ++j) s += e.k(j) * e.in(j);
    e.out(0, s);
  }
  std::vector<long> Structure() const { return {n_}; }

 private:
  int n_;
};

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  const std::string& signs = p.Text("signs");
  if (signs.empty()) throw ParamError("signs", "signs must have at least one + or -");
  std::vector<double> s;
  for (char c : signs) {
    if (c != '+' && c != '-')
      throw ParamError("signs", fmt::format("signs must be made of + and - only, not '{}'", c));
    s.push_back(c == '+' ? 1.0 : -1.0);
  }
  return std::make_unique<Sum>(std::move(s));
}

}  // namespace

extern const PrimitiveType kSum{"Sum",
                                "out = Σ ±in_j, one sign per input",
                                {Text("signs", "++", "one + or - per input; N is its length")},
                                Build,
                                {},
                                "in1 … inN, N = length of signs"};

}  // namespace e2e
