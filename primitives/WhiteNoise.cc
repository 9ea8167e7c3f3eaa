// WhiteNoise: out = sigma·n_k, n_k independent standard Gaussian samples
// (support/Random.h). No inputs; the generator is the block's discrete state,
// seeded from the run's stream for the block (engine/core/Streams.h).
// GCC 12's AVX-512 intrinsics (shifts, rotations, gathers) start from an
// "undefined" register, which its -Wmaybe-uninitialized takes for an
// uninitialized value; the pragma comes before their header is read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <cstring>

#include "engine/core/Catalogue.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "engine/compile/Lanes.h"
#include "engine/core/Streams.h"
#include "primitives/support/Random.h"

namespace e2e {

namespace {

class WhiteNoise final : public Primitive<WhiteNoise> {
 public:
  WhiteNoise(double sigma, std::uint64_t seed)
      : Primitive(Signature().Out("out", "", Through::None).Words(kGaussianWords).Noise()),
        sigma_(sigma),
        seed_(seed) {}
  void Initialize(const Frame& f) const override {
    SeedGaussian(f.words, GeneratorSeed(f.stream, seed_));
  }
  void Output(const Frame& f, Tick) const override { f.out[0] = sigma_ * NextGaussian(f.words); }
  std::shared_ptr<const LaneKernel> Lanes(const std::vector<const Block*>& lanes,
                                          const LaneOptions& options) const override;
  double sigma() const { return sigma_; }

 private:
  double sigma_;
  std::uint64_t seed_;
};

// Lanes: each lane's own generator (the words of a lane are its scalar
// block's). Exact: one after another, the scalar engine's numbers. Fast
// (with AVX2 and glibc's vector math, libmvec): four lanes at once — the
// same xoshiro256** bits and the same uniforms, the Box–Muller logarithm,
// sine and cosine from libmvec (within 4 ulp of libm's), so each sample is
// within a few ulp of the exact one and the streams stay the same streams;
// eight lanes at once where the machine has AVX-512.
#if E2E_LANES_X86 && defined(E2ESIM_HAVE_LIBMVEC)
// Declared for the AVX2 target they are built for: their vector
// arguments pass in ymm registers (clang refuses the call otherwise).
extern "C" {
E2E_TARGET_FMA __m256d _ZGVdN4v_log(__m256d);
E2E_TARGET_FMA __m256d _ZGVdN4v_sin(__m256d);
E2E_TARGET_FMA __m256d _ZGVdN4v_cos(__m256d);
E2E_TARGET_AVX512 __m512d _ZGVeN8v_log(__m512d);
E2E_TARGET_AVX512 __m512d _ZGVeN8v_sin(__m512d);
E2E_TARGET_AVX512 __m512d _ZGVeN8v_cos(__m512d);
}

namespace vector_gaussian {

E2E_TARGET_FMA inline __m256i Rotl(__m256i x, int k) {
  return _mm256_or_si256(_mm256_slli_epi64(x, k), _mm256_srli_epi64(x, 64 - k));
}

// xoshiro256** for four generators; returns each one's next 64 bits.
E2E_TARGET_FMA inline __m256i Next(__m256i s[4]) {
  const __m256i five = _mm256_add_epi64(_mm256_slli_epi64(s[1], 2), s[1]);
  const __m256i r7 = Rotl(five, 7);
  const __m256i result = _mm256_add_epi64(_mm256_slli_epi64(r7, 3), r7);
  const __m256i t = _mm256_slli_epi64(s[1], 17);
  s[2] = _mm256_xor_si256(s[2], s[0]);
  s[3] = _mm256_xor_si256(s[3], s[1]);
  s[1] = _mm256_xor_si256(s[1], s[2]);
  s[0] = _mm256_xor_si256(s[0], s[3]);
  s[2] = _mm256_xor_si256(s[2], t);
  s[3] = Rotl(s[3], 45);
  return result;
}

// (bits >> 11) as a double, exactly (53 bits: two exact halves).
E2E_TARGET_FMA inline __m256d Top53(__m256i bits) {
  const __m256i v = _mm256_srli_epi64(bits, 11);
  const __m256i magic = _mm256_set1_epi64x(0x4330000000000000LL);  // 2^52
  const __m256d two52 = _mm256_set1_pd(4503599627370496.0);
  const __m256i lo = _mm256_and_si256(v, _mm256_set1_epi64x(0xffffffffLL));
  const __m256i hi = _mm256_srli_epi64(v, 32);
  const __m256d dlo = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(lo, magic)), two52);
  const __m256d dhi = _mm256_sub_pd(_mm256_castsi256_pd(_mm256_or_si256(hi, magic)), two52);
  return _mm256_add_pd(_mm256_mul_pd(dhi, _mm256_set1_pd(4294967296.0)), dlo);
}

// Four lanes' samples. Their words are rows (LaneKernel::WordsByRow):
// word i of lane l at w[i·stride + l]. All four have a spare, or none has
// (else the caller draws them one by one).
E2E_TARGET_FMA void Four(std::uint64_t* w, long stride, const double* sigma, double* out) {
  auto row = [&](int i) { return reinterpret_cast<__m256i*>(w + i * stride); };
  const __m256d sig = _mm256_loadu_pd(sigma);
  if (w[5 * stride]) {
    _mm256_storeu_si256(row(5), _mm256_setzero_si256());
    _mm256_storeu_pd(out, _mm256_mul_pd(sig, _mm256_loadu_pd(reinterpret_cast<double*>(row(4)))));
    return;
  }
  __m256i s[4];
  for (int i = 0; i < 4; ++i) s[i] = _mm256_loadu_si256(row(i));
  const __m256d scale = _mm256_set1_pd(0x1.0p-53);
  const __m256d u1 = _mm256_mul_pd(_mm256_add_pd(Top53(Next(s)), _mm256_set1_pd(1.0)), scale);
  const __m256d u2 = _mm256_mul_pd(Top53(Next(s)), scale);
  const __m256d r = _mm256_sqrt_pd(_mm256_mul_pd(_mm256_set1_pd(-2.0), _ZGVdN4v_log(u1)));
  const __m256d angle = _mm256_mul_pd(_mm256_set1_pd(2.0 * M_PI), u2);
  const __m256d spare = _mm256_mul_pd(r, _ZGVdN4v_sin(angle));
  const __m256d sample = _mm256_mul_pd(r, _ZGVdN4v_cos(angle));
  for (int i = 0; i < 4; ++i) _mm256_storeu_si256(row(i), s[i]);
  _mm256_storeu_pd(reinterpret_cast<double*>(row(4)), spare);
  _mm256_storeu_si256(row(5), _mm256_set1_epi64x(1));
  _mm256_storeu_pd(out, _mm256_mul_pd(sig, sample));
}

// The same for eight lanes with AVX-512 (one register each): xoshiro256**
// with its rotations in one instruction, (bits >> 11) converted exactly
// (below 2^53), libmvec's 8-lane logarithm, sine and cosine.
E2E_TARGET_AVX512 inline __m512i Next8(__m512i s[4]) {
  const __m512i five = _mm512_add_epi64(_mm512_slli_epi64(s[1], 2), s[1]);
  const __m512i r7 = _mm512_rol_epi64(five, 7);
  const __m512i result = _mm512_add_epi64(_mm512_slli_epi64(r7, 3), r7);
  const __m512i t = _mm512_slli_epi64(s[1], 17);
  s[2] = _mm512_xor_si512(s[2], s[0]);
  s[3] = _mm512_xor_si512(s[3], s[1]);
  s[1] = _mm512_xor_si512(s[1], s[2]);
  s[0] = _mm512_xor_si512(s[0], s[3]);
  s[2] = _mm512_xor_si512(s[2], t);
  s[3] = _mm512_rol_epi64(s[3], 45);
  return result;
}

E2E_TARGET_AVX512 void Eight(std::uint64_t* w, long stride, const double* sigma, double* out) {
  auto row = [&](int i) { return static_cast<void*>(w + i * stride); };
  const __m512d sig = _mm512_loadu_pd(sigma);
  if (w[5 * stride]) {
    _mm512_storeu_si512(row(5), _mm512_setzero_si512());
    _mm512_storeu_pd(out, _mm512_mul_pd(sig, _mm512_loadu_pd(row(4))));
    return;
  }
  __m512i s[4];
  for (int i = 0; i < 4; ++i) s[i] = _mm512_loadu_si512(row(i));
  const __m512d scale = _mm512_set1_pd(0x1.0p-53);
  const __m512d u1 = _mm512_mul_pd(
      _mm512_add_pd(_mm512_cvtepu64_pd(_mm512_srli_epi64(Next8(s), 11)), _mm512_set1_pd(1.0)),
      scale);
  const __m512d u2 = _mm512_mul_pd(_mm512_cvtepu64_pd(_mm512_srli_epi64(Next8(s), 11)), scale);
  const __m512d r = _mm512_sqrt_pd(_mm512_mul_pd(_mm512_set1_pd(-2.0), _ZGVeN8v_log(u1)));
  const __m512d angle = _mm512_mul_pd(_mm512_set1_pd(2.0 * M_PI), u2);
  const __m512d spare = _mm512_mul_pd(r, _ZGVeN8v_sin(angle));
  const __m512d sample = _mm512_mul_pd(r, _ZGVeN8v_cos(angle));
  for (int i = 0; i < 4; ++i) _mm512_storeu_si512(row(i), s[i]);
  _mm512_storeu_pd(row(4), spare);
  _mm512_storeu_si512(row(5), _mm512_set1_epi64(1));
  _mm512_storeu_pd(out, _mm512_mul_pd(sig, sample));
}

}  // namespace vector_gaussian
#define E2E_VECTOR_GAUSSIAN 1
#else
#define E2E_VECTOR_GAUSSIAN 0
#endif

class WhiteNoiseLanes final : public LaneKernel {
 public:
  WhiteNoiseLanes(std::vector<double> sigma, const LaneOptions& o)
      : sigma_(std::move(sigma)),
        vector_(o.fma && E2E_VECTOR_GAUSSIAN && HaveFma()),
        wide_(vector_ && o.wide && HaveAvx512()) {}
  bool Random() const override { return true; }
  // The vector generators read each word of 4 or 8 lanes with one load.
  bool WordsByRow() const override { return vector_; }
  void Output(const LaneFrame& f, int n, Tick) const override {
    const double* sigma = sigma_.data() + f.first_lane;
    int l = 0;
#if E2E_VECTOR_GAUSSIAN
    if (vector_) {
      const long stride = f.stride_x;
      // Groups whose lanes all have a spare, or none has; others (and the
      // last lanes) one by one.
      auto same = [&](int first, int count) {
        const std::uint64_t* flag = f.words + 5 * stride + first;
        for (int k = 1; k < count; ++k)
          if (flag[k] != flag[0]) return false;
        return true;
      };
      if (wide_)
        for (; l + 8 <= n && same(l, 8); l += 8)
          vector_gaussian::Eight(f.words + l, stride, sigma + l, f.out + l);
      for (; l + 4 <= n; l += 4) {
        if (same(l, 4)) {
          vector_gaussian::Four(f.words + l, stride, sigma + l, f.out + l);
        } else {
          for (int k = l; k < l + 4; ++k) f.out[k] = sigma[k] * ByRow(f.words + k, stride);
        }
      }
      for (; l < n; ++l) f.out[l] = sigma[l] * ByRow(f.words + l, stride);
      return;
    }
#endif
    for (; l < n; ++l)
      f.out[l] = sigma[l] * NextGaussian(f.words + static_cast<long>(l) * kGaussianWords);
  }

 private:
  // One lane's sample from words kept as rows.
  static double ByRow(std::uint64_t* w, long stride) {
    std::uint64_t one[kGaussianWords];
    for (int i = 0; i < kGaussianWords; ++i) one[i] = w[i * stride];
    const double x = NextGaussian(one);
    for (int i = 0; i < kGaussianWords; ++i) w[i * stride] = one[i];
    return x;
  }

  std::vector<double> sigma_;
  bool vector_, wide_;
};

std::shared_ptr<const LaneKernel> WhiteNoise::Lanes(const std::vector<const Block*>& lanes,
                                                    const LaneOptions& options) const {
  std::vector<double> sigma;
  for (const Block* b : lanes) {
    const auto* w = dynamic_cast<const WhiteNoise*>(b);
    if (!w) return nullptr;
    sigma.push_back(w->sigma());
  }
  return std::make_shared<WhiteNoiseLanes>(std::move(sigma), options);
}

std::unique_ptr<Block> Build(const Params& p, const BuildContext&) {
  if (p.Number("sigma") < 0) throw ParamError("sigma", "sigma must not be negative");
  const long seed = p.Integer("seed");
  if (seed < 0) throw ParamError("seed", "seed must not be negative");
  return std::make_unique<WhiteNoise>(p.Number("sigma"), static_cast<std::uint64_t>(seed));
}

}  // namespace

extern const PrimitiveType kWhiteNoise{
    "WhiteNoise",
    "independent Gaussian samples of standard deviation sigma",
    {Num("sigma", "1", "", "standard deviation"),
     Int("seed", "0", "mixed with the run's seed and the block's path into its stream")},
    Build};

}  // namespace e2e
