// Gain: out = k·in, direct feedthrough, linear.
#include "engine/core/Catalogue.h"

namespace e2e {

namespace {

class Gain final : public Primitive<Gain> {
 public:
  explicit Gain(double k)
      : Primitive(Signature().In("in").Out("out", "", Through::All).Linear()), k_(k), m_{k} {}
  void Output(const Frame& f, Tick) const override { f.out[0] = k_ * *f.in[0]; }
  const std::vector<double>* MatrixForm() const override { return &m_; }

 private:
  double k_;
  std::vector<double> m_;
};

}  // namespace

extern const PrimitiveType kGain{
    "Gain",
    "out = k·in",
    {Required(Num("k", "", "", "the gain"))},
    [](const Params& p, const BuildContext&) -> std::unique_ptr<Block> {
      return std::make_unique<Gain>(p.Number("k"));
    },
    {{"k", "1"}}};

}  // namespace e2e
