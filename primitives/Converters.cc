// The real-time system's converters and its rate changers (docs/multirate.md).
//
// ADC: volts in, counts out:
//   counts = clamp(round(in · 2^(bits−1) / range + n_k), −2^(bits−1), 2^(bits−1) − 1)
//   `range` the full scale ±range volts (default 20: LIGO's 16-bit ADCs
//   read ±20 V), `bits` (16), `noise` the RMS of white noise added before
//   rounding, in counts (0: none; its stream as WhiteNoise's). round() is to
//   the nearest count, halves away from zero.
// DAC: counts in, volts out: the counts rounded (halves away from zero, as
//   the real-time code's +0.5/−0.5 before its cast) and clamped to ±limit
//   (default 2^(bits−1) − 1), then out = counts · range / 2^(bits−1)
//   (`range` default 10: ±10 V for 2^15 counts). Between its steps the
//   output holds: a DAC at the controller's rate read by a faster mirror is
//   a zero-order hold.
// Decimate: the anti-alias filter of a rate change by `factor`, run at the
//   fast rate (the block's own); blocks at rate/factor read (sample) its
//   output. filter="rcg" is the real-time code's own (advLigoRTS
//   src/fe/controller.c, feCoeff2x/4x/16x/32x: two biquads and a gain,
//   designed for the IOP at 65536 Hz, so the block must run at 65536 Hz and
//   factor be 2, 4, 16 or 32); `design` a foton design string at the block's
//   rate instead; filter="none" passes the input.
// Upsample: the anti-image filter of a rate change by `factor`, run at the
//   fast rate, its input read from rate/factor. filter="rcg" as the
//   real-time code's DAC path: the slow sample enters the filter on the
//   first fast step of its period and zeros on the others, and the output
//   is multiplied by factor; `design`: the held input filtered by the
//   design; "none": the held input.
// Ramp: out = from + (to − from)·clamp((t − start)/duration, 0, 1); a
//   duration of 0 is a step at `start`.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <memory>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Streams.h"
#include "engine/kernels/Sections.h"
#include "primitives/Filter.h"
#include "primitives/support/FilterDesign.h"
#include "primitives/support/Random.h"

namespace e2e {

// The real-time code's filter for a rate change by `factor` at 65536 Hz;
// false if it has none.
bool RcgDecimationFilter(long factor, Cascade* out);

namespace {

// Rounding to the nearest integer, halves away from 0.
template <class T>
E2E_INLINE T RoundHalfAway(T v) {
  return Select(v >= T{}, Floor(v + 0.5), Ceil(v - 0.5));
}

// What a converter is in the linearization: its gain, without rounding or clipping.
class MeanGain final : public Bodied<MeanGain> {
 public:
  explicit MeanGain(double k)
      : Bodied(Signature().In("in").Out("out", "", Through::All).Linear(), {k}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    e.out(0, e.k(0) * e.in(0));
  }
};

Signature AdcSignature(double noise) {
  Signature s;
  s.In("in", "V").Out("out", "counts", Through::All).Samples();
  if (noise > 0) s.Words(kGaussianWords);
  return s;
}

// Constants: counts per volt, the lowest and highest count, the noise (counts RMS).
class Adc final : public Bodied<Adc> {
 public:
  Adc(double scale, double lo, double hi, double noise, std::uint64_t seed)
      : Bodied(AdcSignature(noise), {scale, lo, hi, noise}),
        small_(std::make_shared<MeanGain>(scale)),
        noisy_(noise > 0),
        seed_(seed) {}
  void Initialize(const Frame& f) const override {
    if (noisy_) SeedGaussian(f.words, GeneratorSeed(f.stream, seed_));
  }
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    T c = e.in(0) * e.k(0);
    if (noisy_) c = c + e.k(3) * NextGaussianOf<T, typename E::U>(WordsOf<E>{e, 0});
    c = RoundHalfAway(c);
    const T lo = T{} + e.k(1), hi = T{} + e.k(2);
    e.out(0, Select(c < lo, lo, Select(c > hi, hi, c)));
  }
  std::vector<long> Structure() const { return {noisy_}; }
  const Block* SmallSignal() const override { return small_.get(); }

 private:
  std::shared_ptr<const MeanGain> small_;
  bool noisy_;
  std::uint64_t seed_;
};

// Constants: the limit in counts, volts per count.
class Dac final : public Bodied<Dac> {
 public:
  Dac(double limit, double volts_per_count)
      : Bodied(Signature().In("in", "counts").Out("out", "V", Through::All).Samples(),
               {limit, volts_per_count}),
        small_(std::make_shared<MeanGain>(volts_per_count)) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    const T c = RoundHalfAway(e.in(0)), hi = T{} + e.k(0), lo = -hi;
    e.out(0, Select(c < lo, lo, Select(c > hi, hi, c)) * e.k(1));
  }
  const Block* SmallSignal() const override { return small_.get(); }

 private:
  std::shared_ptr<const MeanGain> small_;
};

// Constants: from, to, start, duration.
class Ramp final : public Bodied<Ramp> {
 public:
  Ramp(double from, double to, double start, double duration)
      : Bodied(Signature().Out("out", "", Through::None), {from, to, start, duration}) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    const T t = T{} + e.t(), start = T{} + e.k(2), duration = T{} + e.k(3), zero{}, one = T{} + 1.0,
            from = T{} + e.k(0), to = T{} + e.k(1);
    T s = Select(duration > zero, (t - start) / duration, Select(t >= start, one, zero));
    s = Select(s < zero, zero, Select(s > one, one, s));
    e.out(0, Select(s == one, to, from + (to - from) * s));
  }
};

std::unique_ptr<Block> BuildAdc(const Params& p, const BuildContext&) {
  const double range = p.Number("range");
  const long bits = p.Integer("bits");
  const double noise = p.Number("noise");
  const long seed = p.Integer("seed");
  const double full = std::ldexp(1.0, static_cast<int>(bits - 1));
  return std::make_unique<Adc>(full / range, -full, full - 1, noise,
                               static_cast<std::uint64_t>(seed));
}

std::unique_ptr<Block> BuildDac(const Params& p, const BuildContext&) {
  const double range = p.Number("range");
  const long bits = p.Integer("bits");
  const double full = std::ldexp(1.0, static_cast<int>(bits - 1));
  double limit = full - 1;
  if (p.Given("limit")) {
    limit = p.Number("limit");
    if (!(limit > 0) || limit > full || limit != std::floor(limit))
      throw ParamError("limit",
                       fmt::format("the limit is a whole number of counts from 1 to {:g}", full));
  }
  return std::make_unique<Dac>(limit, range / full);
}

std::unique_ptr<Block> BuildRamp(const Params& p, const BuildContext&) {
  return std::make_unique<Ramp>(p.Number("from"), p.Number("to"), p.Number("start"),
                                p.Number("duration"));
}

Cascade RateFilter(const Params& p, const BuildContext& c, long factor, bool* zero_pad) {
  const std::string& kind = p.Text("filter");
  *zero_pad = false;
  if (p.Given("design")) {
    if (p.Given("filter"))
      throw ParamError("filter", "give either filter=\"rcg\"|\"none\" or design, not both");
    return DesignCascade(p, c, kPrewarpEachRoot);
  }
  if (kind == "none") return Cascade{};
  if (c.rate != 65536)
    throw ParamError("filter", fmt::format("the real-time code's filters are designed at 65536 Hz "
                                           "(the IOP); this block runs at {:g} Hz (give rate= on "
                                           "it, a design, or filter=\"none\")",
                                           c.rate));
  Cascade out;
  if (!RcgDecimationFilter(factor, &out))
    throw ParamError("factor", fmt::format("the real-time code has filters for factors 2, 4, 16 "
                                           "and 32 (32, 16, 4 and 2 kHz models), not {}",
                                           factor));
  *zero_pad = true;
  return out;
}

// Decimate and Upsample: a cascade at the fast rate; Upsample's zero padding
// passes the input (times the factor) on the first fast step of each slow
// one only. Constants: the padding gain, then the sections.
class RateChange final : public Bodied<RateChange> {
 public:
  RateChange(const Cascade& c, long factor, bool up, bool zero_pad)
      : Bodied(Signature(up, factor, c), Constants(zero_pad ? static_cast<double>(factor) : 0, c)),
        factor_(factor),
        pad_(zero_pad),
        count_(static_cast<int>(c.sections.size())) {}
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    const T u = !pad_ ? e.in(0) : (e.step() % factor_ == 0 ? e.k(0) * e.in(0) : T{});
    e.out(0, CascadeOf<kOutput>(e, 1, 0, 0, count_, u));
  }
  template <class E>
  E2E_INLINE void Next(E& e) const {
    CascadeOf<kCommit>(e, 1, 0, 0, count_, typename E::T{});
  }
  std::vector<long> Structure() const { return {factor_, pad_, count_}; }

 private:
  static std::vector<double> Constants(double pad, const Cascade& c) {
    std::vector<double> k = {pad};
    for (const Section& s : c.sections) k.insert(k.end(), {s.b0, s.c0, s.c1, s.d0, s.d1});
    return k;
  }
  static e2e::Signature Signature(bool up, long factor, const Cascade& c) {
    e2e::Signature s;
    s.In("in").Out("out", "", Through::All);
    for (size_t j = 0; j < c.sections.size(); ++j)
      s.State("sec" + std::to_string(j + 1) + ".x1").State("sec" + std::to_string(j + 1) + ".x2");
    s.Scratch(static_cast<int>(c.sections.size())).Linear();
    return up ? s.Upsamples(factor) : s.Decimates(factor);
  }
  long factor_;
  bool pad_;
  int count_;
};

std::unique_ptr<Block> BuildDecimate(const Params& p, const BuildContext& c) {
  const long factor = p.Integer("factor");
  bool pad;
  const Cascade cascade = RateFilter(p, c, factor, &pad);
  return std::make_unique<RateChange>(cascade, factor, false, false);
}

std::unique_ptr<Block> BuildUpsample(const Params& p, const BuildContext& c) {
  const long factor = p.Integer("factor");
  bool pad;
  const Cascade cascade = RateFilter(p, c, factor, &pad);
  return std::make_unique<RateChange>(cascade, factor, true, pad);
}

}  // namespace

// The real-time code's decimation filters for the IOP at 65536 Hz, as its
// source lists them: gain, then per biquad a1 a2 b1 b2 of
// (1 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²). feCoeff16x is given there in
// its "biquad form" (a11, a12, c1, c2), converted here: a1 = −a11 − 1,
// a2 = a11 − a12, b1 = c1 + a1, b2 = c2 + a2 − c1.
bool RcgDecimationFilter(long factor, Cascade* out) {
  static const std::array<double, 9> k2x = {0.053628649721183, -1.25687596603711, 0.57946661417301,
                                            0.00000415782507,  1.00000000000000,  -0.79382359542546,
                                            0.88797791037820,  1.29081406322442,  1.00000000000000};
  static const std::array<double, 9> k4x = {0.014805052402446, -1.71662585474518, 0.78495484219691,
                                            -1.41346289716898, 0.99893884152400,  -1.68385964238855,
                                            0.93734519457266,  0.00000127375260,  0.99819981588176};
  static const std::array<double, 9> k32x = {
      0.010581064947739, -1.90444302586137, 0.91078434629894,  -1.96090276933603, 0.99931924465090,
      -1.92390910024681, 0.93366146580083,  -1.84652529182276, 0.99866506867980};
  std::array<double, 9> k16x;
  {
    const double g = 0.010203728365;
    const double bq[2][4] = {
        {0.8052941009065100, -0.0241751519071000, 0.3920490703701900, 0.5612099784288400},
        {0.8339678987936501, -0.0376022631287799, -0.0131581721533700, 0.1145865116421301}};
    k16x[0] = g;
    for (int s = 0; s < 2; ++s) {
      const double a11 = bq[s][0], a12 = bq[s][1], c1 = bq[s][2], c2 = bq[s][3];
      const double a1 = -a11 - 1, a2 = a11 - a12, b1 = c1 + a1, b2 = c2 + a2 - c1;
      k16x[1 + 4 * s] = a1;
      k16x[2 + 4 * s] = a2;
      k16x[3 + 4 * s] = b1;
      k16x[4 + 4 * s] = b2;
    }
  }
  const std::array<double, 9>* k = factor == 2    ? &k2x
                                   : factor == 4  ? &k4x
                                   : factor == 16 ? &k16x
                                   : factor == 32 ? &k32x
                                                  : nullptr;
  if (!k) return false;
  std::vector<std::array<double, 6>> rows;
  for (int s = 0; s < 2; ++s) {
    const double g = s == 0 ? (*k)[0] : 1.0;
    rows.push_back(
        {g, g * (*k)[3 + 4 * s], g * (*k)[4 + 4 * s], 1.0, (*k)[1 + 4 * s], (*k)[2 + 4 * s]});
  }
  *out = FromSos(rows);
  return true;
}

extern const PrimitiveType kADC{
    "ADC",
    "analog-to-digital converter: volts to counts, rounded and clipped, optional white noise",
    {Num("range", "20", "V", "full scale: ±range volts are ±2^(bits−1) counts").In("(0, inf)"),
     Int("bits", "16", "resolution").In("[2, 32]"),
     Num("noise", "0", "", "RMS of white noise added before rounding, in counts").In("[0, inf)"),
     Int("seed", "0", "of the noise, mixed with the run's seed and the block's path")
         .In("[0, inf)")},
    BuildAdc};

extern const PrimitiveType kDAC{
    "DAC",
    "digital-to-analog converter: counts rounded and clipped to volts, held between steps",
    {Num("range", "10", "V", "full scale: ±2^(bits−1) counts are ±range volts").In("(0, inf)"),
     Int("bits", "16", "resolution").In("[2, 32]"),
     Num("limit", "", "", "the clip in counts (default 2^(bits−1) − 1)")},
    BuildDac};

std::vector<ParamSpec> RateParams() {
  return {
      Int("factor", "", "the rate ratio").In("[1, 1048576]"),
      Text("filter", "rcg", "the real-time code's (at 65536 Hz), or none").OneOf({"rcg", "none"}),
      Text("design", "", "a foton design string at the block's rate, instead")};
}

extern const PrimitiveType kDecimate{
    "Decimate",
    "the anti-alias filter of a rate change: its readers run at rate/factor",
    RateParams(),
    BuildDecimate,
    {{"factor", "4"}, {"filter", "none"}}};

extern const PrimitiveType kUpsample{
    "Upsample",
    "the anti-image filter of a rate change: it reads a signal at rate/factor",
    RateParams(),
    BuildUpsample,
    {{"factor", "4"}, {"filter", "none"}}};

extern const PrimitiveType kRamp{
    "Ramp",
    "out goes from `from` to `to` linearly over `duration` s from "
    "`start`",
    {Num("from", "0", "", "the value before start"),
     Num("to", "1", "", "the value after start + duration"),
     Num("start", "0", "s", "when the ramp begins"),
     Num("duration", "1", "s", "the ramp time (0: a step)").In("[0, inf)")},
    BuildRamp};

}  // namespace e2e
