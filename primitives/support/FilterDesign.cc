#include "primitives/support/FilterDesign.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace e2e {

namespace {

constexpr double kTwoPi = 2 * M_PI;

bool IsReal(Complex c) { return std::fabs(c.imag()) <= 1e-12 * std::max(1.0, std::abs(c)); }

// Groups roots into pairs: each complex root with its conjugate, then the
// real roots two by two, ordered by magnitude. Throws if a complex root has
// no conjugate.
std::vector<std::pair<Complex, Complex>> Pairs(std::vector<Complex> roots) {
  std::vector<std::pair<Complex, Complex>> pairs;
  std::vector<Complex> reals;
  std::vector<bool> used(roots.size(), false);
  for (size_t i = 0; i < roots.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    if (IsReal(roots[i])) {
      reals.push_back(roots[i].real());
      continue;
    }
    size_t best = roots.size();
    for (size_t j = 0; j < roots.size(); ++j)
      if (!used[j] && std::abs(roots[j] - std::conj(roots[i])) <= 1e-9 * std::abs(roots[i]))
        best = j;
    if (best == roots.size()) throw std::invalid_argument("complex root without its conjugate");
    used[best] = true;
    pairs.push_back({roots[i], std::conj(roots[i])});
  }
  std::sort(reals.begin(), reals.end(),
            [](Complex a, Complex b) { return std::abs(a) < std::abs(b); });
  for (size_t i = 0; i + 1 < reals.size(); i += 2) pairs.push_back({reals[i], reals[i + 1]});
  if (reals.size() % 2) pairs.push_back({reals.back(), Complex(1.0)});  // a root at z = 0: e = 1
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) {
    return std::abs(a.first) + std::abs(a.second) < std::abs(b.first) + std::abs(b.second);
  });
  return pairs;
}

void CheckConjugates(const std::vector<Complex>& roots, const char* what) {
  try {
    Pairs(roots);
  } catch (const std::invalid_argument&) {
    throw std::invalid_argument(std::string("a complex ") + what +
                                " must come with its conjugate (a+bi and a-bi)");
  }
}

}  // namespace

Complex AnalogZpk::Response(double f) const {
  const Complex s(0, kTwoPi * f);
  Complex h = gain;
  for (Complex z : zeros) h *= s - z;
  for (Complex p : poles) h /= s - p;
  return h;
}

void AnalogZpk::Append(const AnalogZpk& o) {
  zeros.insert(zeros.end(), o.zeros.begin(), o.zeros.end());
  poles.insert(poles.end(), o.poles.begin(), o.poles.end());
  gain *= o.gain;
}

AnalogZpk ZpkFromRoots(const std::vector<Complex>& zeros, const std::vector<Complex>& poles,
                       double gain, const std::string& plane_text) {
  std::string plane;
  for (char c : plane_text) plane += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (plane != "s" && plane != "f" && plane != "n")
    throw std::invalid_argument("plane must be \"s\", \"f\" or \"n\", not \"" + plane_text + "\"");
  CheckConjugates(zeros, "zero");
  CheckConjugates(poles, "pole");
  AnalogZpk out;
  double k = gain;
  auto convert = [&](const std::vector<Complex>& roots, std::vector<Complex>& into, bool zero) {
    for (Complex r : roots) {
      if (plane == "s") {
        into.push_back(r);
      } else if (plane == "f") {
        into.push_back(kTwoPi * r);  // s = 2πr; the factor (s − 2πr), gain as given
      } else {
        // n: s = −2πr, the factor normalized by |2πr|: 1 at DC for a stable
        // root, −1 for a real root in the right half-plane; a root at 0
        // keeps the factor s/2π.
        into.push_back(-kTwoPi * r);
        const double scale = std::abs(r) != 0 ? kTwoPi * std::abs(r) : kTwoPi;
        k = zero ? k / scale : k * scale;
      }
    }
  };
  convert(zeros, out.zeros, true);
  convert(poles, out.poles, false);
  out.gain = k;
  return out;
}

Cascade Bilinear(const AnalogZpk& zpk, double rate, double prewarp_hz) {
  return BilinearScaled(zpk, rate, prewarp_hz, 0);
}

namespace {

// Foton's rule: each root keeps its angle and moves to the magnitude whose
// image under s = 2·rate·(z − 1)/(z + 1) is its own frequency,
// |s| → 2·rate·tan(|s|/(2·rate)); the gain moves with the roots so that the
// value at DC stays. A root at Nyquist goes to s = ∞ (z = −1); one between
// Nyquist and the sampling rate crosses to the other side of the origin
// (tan < 0), as foton keeps them; at or beyond the rate it is refused.
AnalogZpk WarpEachRoot(const AnalogZpk& zpk, double rate) {
  const double c = 2 * rate;
  AnalogZpk warped;
  warped = zpk;
  double scale = 1;
  auto warp = [&](std::vector<Complex>& roots, bool zero) {
    for (Complex& r : roots) {
      const double m = std::abs(r);
      if (m == 0) continue;
      if (m / c >= M_PI)
        throw std::invalid_argument(
            fmt::format("a {} at {:g} Hz is at or above the sampling rate ({:g} Hz), where "
                        "foton's prewarp is not established",
                        zero ? "zero" : "pole", m / kTwoPi, rate));
      const double f = c * std::tan(m / c) / m;
      const bool was_right = r.imag() == 0 && r.real() > 0;
      r *= f;
      scale = zero ? scale / f : scale * f;
      // The sign foton's stored sections show for a real root in the right
      // half-plane after the warp (docs/filters.md, "Roots in the right
      // half-plane"): its factor is −1 at DC while the root lies below
      // 2·rate (its image z = (c + a)/(c − a) beyond +1) and +1 above (z
      // beyond −1); the warp above kept the DC value the root had before.
      if (r.imag() == 0 && r.real() > 0) {
        const bool minus = r.real() < c;
        if (minus != was_right) scale = -scale;
      }
    }
  };
  warp(warped.zeros, true);
  warp(warped.poles, false);
  warped.gain *= scale;
  return warped;
}

// The gain k·Π(c − z)/Π(c − p) summed in logarithms: for many roots far
// from 1 rad/s, whose products leave the range of a double on the way.
Complex LogGain(const AnalogZpk& zpk, double c, double log10_scale) {
  double lg = (zpk.gain == 0.0 ? -INFINITY : std::log10(std::abs(zpk.gain))) + log10_scale;
  Complex phase = zpk.gain == 0.0 ? 1.0 : zpk.gain / std::abs(zpk.gain);
  for (Complex a : zpk.zeros) {
    lg += std::log10(std::abs(c - a));
    phase *= (c - a) / std::abs(c - a);
  }
  for (Complex a : zpk.poles) {
    lg -= std::log10(std::abs(c - a));
    phase /= (c - a) / std::abs(c - a);
  }
  return std::pow(10.0, lg) * phase;
}

// The sections of roots e = 1 − z (poles ep, zeros ez) and gain k.
Cascade SectionsOf(std::vector<Complex> ez, std::vector<Complex> ep, Complex k) {
  while (ez.size() < ep.size()) ez.push_back(2.0);  // zeros at z = −1 (s = ∞)
  if (ep.size() % 2) {
    ep.push_back(1.0);  // pole and zero at z = 0: an even number of roots
    ez.push_back(1.0);
  }
  const auto pp = Pairs(ep), zp = Pairs(ez);
  Cascade out;
  for (size_t i = 0; i < pp.size(); ++i) {
    Section s;
    const double d1 = (pp[i].first + pp[i].second).real();
    const double d0 = (pp[i].first * pp[i].second).real();
    const double n1 = (zp[i].first + zp[i].second).real();
    const double n0 = (zp[i].first * zp[i].second).real();
    s.d1 = d1;
    s.d0 = d0;
    s.c1 = n1 - d1;
    s.c0 = n0 - d0;
    out.sections.push_back(s);
  }
  if (out.sections.empty()) out.sections.push_back(Section{1, 0, 0, 1, 1});
  Section& first = out.sections.front();
  first.b0 *= k.real();
  first.c0 *= k.real();
  first.c1 *= k.real();
  return out;
}

}  // namespace

Cascade BilinearScaled(const AnalogZpk& zpk, double rate, double prewarp_hz, double log10_scale) {
  if (zpk.zeros.size() > zpk.poles.size())
    throw std::invalid_argument("more zeros than poles: the filter is not proper");
  double c = 2 * rate;
  if (prewarp_hz > 0) {
    const double w = kTwoPi * prewarp_hz;
    if (prewarp_hz >= rate / 2) throw std::invalid_argument("prewarp must be below Nyquist");
    c = w / std::tan(w / (2 * rate));
  } else if (prewarp_hz == kPrewarpEachRoot) {
    return BilinearScaled(WarpEachRoot(zpk, rate), rate, kPrewarpNone, log10_scale);
  }
  // s = c·(z − 1)/(z + 1) maps a root a to z = (c + a)/(c − a); we keep
  // e = 1 − z = −2a/(c − a) and the factor (c − a) of the gain.
  Complex k = zpk.gain;
  std::vector<Complex> ez, ep;
  for (Complex a : zpk.zeros) {
    if (std::abs(c - a) == 0) throw std::invalid_argument("a zero maps to z = ∞");
    k *= c - a;
    ez.push_back(-2.0 * a / (c - a));
  }
  for (Complex a : zpk.poles) {
    if (std::abs(c - a) == 0) throw std::invalid_argument("a pole maps to z = ∞");
    k /= c - a;
    ep.push_back(-2.0 * a / (c - a));
  }
  if (log10_scale != 0 || !std::isfinite(k.real()) || (k == 0.0 && zpk.gain != 0.0)) {
    k = LogGain(zpk, c, log10_scale);
    if (!std::isfinite(k.real()))
      throw std::invalid_argument("the overall gain is out of the range of a double");
  }
  return SectionsOf(std::move(ez), std::move(ep), k);
}

Cascade BilinearInFotonsArithmetic(const AnalogZpk& zpk, double rate) {
  Cascade exact = Bilinear(zpk, rate);  // the pairing, the order, the gain, the refusals
  const AnalogZpk w = WarpEachRoot(zpk, rate);
  const double c = 2 * rate;
  // Each root's image z = (c + a)/(c − a) in plain double, as foton forms
  // it; e = 1 − z for pairing as Bilinear pairs.
  auto images = [&](const std::vector<Complex>& roots, size_t pad) {
    std::vector<Complex> e;
    for (Complex a : roots) e.push_back(1.0 - (c + a) / (c - a));
    while (e.size() < pad) e.push_back(2.0);  // z = −1
    return e;
  };
  std::vector<Complex> ep = images(w.poles, 0), ez = images(w.zeros, w.poles.size());
  if (ep.size() % 2) ep.push_back(1.0), ez.push_back(1.0);
  const auto pp = Pairs(ep), zp = Pairs(ez);
  if (pp.size() != exact.sections.size()) return exact;
  for (size_t i = 0; i < pp.size(); ++i) {
    // The direct form's a1 = −(z1 + z2), a2 = z1·z2 rounded as foton stores
    // them, then the delta form from those as a stored section is read.
    const Complex p1 = 1.0 - pp[i].first, p2 = 1.0 - pp[i].second;
    const Complex q1 = 1.0 - zp[i].first, q2 = 1.0 - zp[i].second;
    const double a1 = -(p1 + p2).real(), a2 = (p1 * p2).real();
    const double b1 = -(q1 + q2).real(), b2 = (q1 * q2).real();
    Section& s = exact.sections[i];
    const double g = s.b0;
    s.d1 = 2 + a1;
    s.d0 = (1 + a1) + a2;
    s.c1 = g * ((2 + b1) - s.d1);
    s.c0 = g * (((1 + b1) + b2) - s.d0);
  }
  return exact;
}

Cascade FromSos(const std::vector<std::array<double, 6>>& sos) {
  Cascade out;
  for (const auto& row : sos) {
    for (double v : row)
      if (!std::isfinite(v)) throw std::invalid_argument("a coefficient is not finite");
    if (row[3] == 0) throw std::invalid_argument("a0 must not be 0");
    const double b0 = row[0] / row[3], b1 = row[1] / row[3], b2 = row[2] / row[3];
    const double a1 = row[4] / row[3], a2 = row[5] / row[3];
    Section s;
    s.b0 = b0;
    s.d1 = 2 + a1;
    s.d0 = 1 + a1 + a2;
    s.c1 = (2 * b0 + b1) - b0 * s.d1;
    s.c0 = (b0 + b1 + b2) - b0 * s.d0;
    out.sections.push_back(s);
  }
  return out;
}

bool ParseComplex(const std::string& raw, Complex* value) {
  std::string t;
  for (char ch : raw)
    if (!std::isspace(static_cast<unsigned char>(ch))) t += ch;
  if (t.empty()) return false;
  auto number = [](const std::string& s, double* v) {
    if (s.empty()) return false;
    char* end = nullptr;
    *v = std::strtod(s.c_str(), &end);
    return *end == '\0';
  };
  if (t.back() != 'i' && t.find("i*") == std::string::npos && t.find("*i") == std::string::npos) {
    double re;
    if (!number(t, &re)) return false;
    *value = re;
    return true;
  }
  // Split at the last sign that is not an exponent's nor the imaginary
  // part's own (foton writes -0.0025+i*-0.0125).
  size_t split = std::string::npos;
  for (size_t i = 1; i < t.size(); ++i)
    if ((t[i] == '+' || t[i] == '-') && std::string("eE*+-").find(t[i - 1]) == std::string::npos)
      split = i;
  std::string re_text = split == std::string::npos ? "0" : t.substr(0, split);
  std::string im_text = split == std::string::npos ? t : t.substr(split);
  // im_text: "+bi", "-bi", "+i*b", "bi", "i"
  std::string sign;
  if (!im_text.empty() && (im_text[0] == '+' || im_text[0] == '-')) {
    sign = im_text.substr(0, 1);
    im_text = im_text.substr(1);
  }
  if (im_text.rfind("i*", 0) == 0)
    im_text = im_text.substr(2);
  else if (im_text.size() > 2 && im_text.compare(im_text.size() - 2, 2, "*i") == 0)
    im_text.resize(im_text.size() - 2);
  else if (!im_text.empty() && im_text.back() == 'i')
    im_text.pop_back();
  else
    return false;
  if (im_text.empty()) im_text = "1";
  double re, im;
  if (!number(re_text, &re) || !number(im_text, &im)) return false;
  *value = Complex(re, sign == "-" ? -im : im);
  return true;
}

namespace {

// A recursive-descent reader of foton design strings.
class DesignParser {
 public:
  DesignParser(const std::string& s, double rate, const DesignNames& names,
               std::vector<std::string>* notes)
      : s_(s), rate_(rate), names_(names), notes_(notes) {}

  AnalogZpk Parse() {
    AnalogZpk out = Proper(Term());
    Space();
    // Factors multiply, with or without '*': zpk(...)gain(2) as foton writes it.
    while (i_ < s_.size() &&
           (s_[i_] == '*' || std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) {
      if (s_[i_] == '*') ++i_;
      out.Append(Proper(Term()));
      Space();
    }
    if (i_ != s_.size()) throw DesignError(i_, "expected '*' or the end of the design");
    if (rate_ > 0) {
      auto note = [&](const std::vector<Complex>& roots, const char* what) {
        for (const Complex& r : roots)
          if (std::abs(r) >= M_PI * rate_ && std::abs(r) < kTwoPi * rate_)
            Note(
                fmt::format("a {} at {:g} Hz is at or above the Nyquist frequency ({:g} Hz): "
                            "foton's prewarp moves it {}",
                            what, std::abs(r) / kTwoPi, rate_ / 2,
                            std::abs(r) <= M_PI * rate_ * (1 + 1e-12)
                                ? "to z = −1"
                                : "across the origin, to the far side of z = −1"));
      };
      note(out.zeros, "zero");
      note(out.poles, "pole");
    }
    return out;
  }

 private:
  // Foton makes each improper factor proper on its own (inside a product
  // too), with poles at |s| = 2·rate rad/s before its prewarp: pairs of
  // Q 1/√2, each unity at DC, and for an odd excess one real pole whose
  // factor is −2·rate/(s + 2·rate), negative at DC. Read from its stored
  // coefficients (tests/data/foton: SR2_IP_TEST_L, PR3_SF_FF_Z,
  // PRM_BF_DAMP_GAS, SRM_IM_DAMP_P).
  AnalogZpk Proper(AnalogZpk f) const {
    if (rate_ <= 0 || f.zeros.size() <= f.poles.size()) return f;
    const double w = 2 * rate_;
    size_t missing = f.zeros.size() - f.poles.size();
    for (; missing >= 2; missing -= 2) {
      f.poles.push_back(std::polar(w, 0.75 * M_PI));
      f.poles.push_back(std::polar(w, -0.75 * M_PI));
      f.gain *= w * w;
    }
    if (missing) {
      f.poles.push_back(-w);
      f.gain *= -w;
    }
    return f;
  }

  struct Arg {
    enum Kind { kNumber, kList, kString } kind;
    double number = 0;
    std::vector<Complex> list;
    std::string text;
    size_t at = 0;
  };

  void Space() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }

  AnalogZpk Term() {
    Space();
    const size_t start = i_;
    if (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) {
      AnalogZpk g;  // a bare number: a constant factor
      g.gain = Number();
      return g;
    }
    std::string name;
    while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_'))
      name += static_cast<char>(std::tolower(static_cast<unsigned char>(s_[i_++])));
    if (name.empty()) throw DesignError(start, "expected a function such as zpk(...)");
    Space();
    if (i_ >= s_.size() || s_[i_] != '(') throw DesignError(i_, "expected '(' after " + name);
    ++i_;
    std::vector<Arg> args;
    Space();
    if (i_ < s_.size() && s_[i_] == ')') {
      ++i_;
    } else {
      while (true) {
        Space();
        if (i_ < s_.size() && (s_[i_] == ',' || s_[i_] == ')') && !args.empty()) {
          // An empty argument, as in zpk(z,p,k,,"n"): foton skips it (the
          // stored coefficients of such designs are those without it).
          Note(
              fmt::format("an empty argument of {}(...) at character {} is skipped, as foton "
                          "does",
                          name, i_ + 1));
        } else {
          args.push_back(Argument());
        }
        Space();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == ')') {
          ++i_;
          break;
        }
        throw DesignError(i_, "expected ',' or ')' in " + name + "(...)");
      }
    }
    return Call(name, args, start);
  }

  double Number() {
    Space();
    const char* begin = s_.c_str() + i_;
    char* end = nullptr;
    const double v = std::strtod(begin, &end);
    if (end == begin) throw DesignError(i_, "expected a number");
    i_ += end - begin;
    return v;
  }

  Arg Argument() {
    Space();
    Arg a;
    a.at = i_;
    if (i_ < s_.size() && (s_[i_] == '"' || s_[i_] == '\'')) {
      const size_t close = s_.find(s_[i_], i_ + 1);
      if (close == std::string::npos) throw DesignError(i_, "unterminated string");
      a.kind = Arg::kString;
      a.text = s_.substr(i_ + 1, close - i_ - 1);
      i_ = close + 1;
    } else if (i_ < s_.size() && s_[i_] == '[') {
      ListArgument(&a);
    } else {
      NumberArgument(&a);
    }
    return a;
  }

  // "[r1; r2 …]": roots, numbers or names of the diagram.
  void ListArgument(Arg* out) {
    Arg& a = *out;
    a.kind = Arg::kList;
    ++i_;
    while (true) {
      Space();
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        break;
      }
      const size_t at = i_;
      std::string item;
      while (i_ < s_.size() && s_[i_] != ';' && s_[i_] != ',' && s_[i_] != ']' &&
             !std::isspace(static_cast<unsigned char>(s_[i_])))
        item += s_[i_++];
      if (i_ >= s_.size()) throw DesignError(at, "unterminated list: expected ']'");
      // A root written with a leading dot, ".1": foton read it without
      // the dot (L1LSC LSC_POPAIR_B_RF90_I, zpk([],[.1],1,"n"), stored as
      // a pole at 1 Hz), and so does this, saying so.
      if (item.size() > 1 && item[0] == '.' &&
          std::all_of(item.begin() + 1, item.end(),
                      [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); })) {
        Note(
            fmt::format("a root written '{}' is read as {}, as foton reads it; write {}, or 0{} "
                        "if that is what was meant",
                        item, item.substr(1), item.substr(1), item));
        item = item.substr(1);
      }
      Complex c;
      if (!item.empty() && !ParseComplex(item, &c)) c = Named(item, at);
      if (!item.empty()) a.list.push_back(c);
      Space();
      if (i_ < s_.size() && (s_[i_] == ';' || s_[i_] == ',')) ++i_;
    }
  }

  // The text up to the next ',' or ')' outside parentheses: a number, or an
  // expression of the diagram's names.
  void NumberArgument(Arg* out) {
    Arg& a = *out;
    a.kind = Arg::kNumber;
    // The text up to the next ',' or ')' outside parentheses: a number, or
    // an expression of the diagram's names.
    size_t end = i_;
    for (int depth = 0; end < s_.size(); ++end) {
      const char ch = s_[end];
      if (ch == '(' || ch == '[') ++depth;
      if ((ch == ')' || ch == ']') && depth-- == 0) break;
      if (ch == ',' && depth == 0) break;
    }
    std::string item = s_.substr(i_, end - i_);
    while (!item.empty() && std::isspace(static_cast<unsigned char>(item.back()))) item.pop_back();
    char* stop = nullptr;
    const double v = std::strtod(item.c_str(), &stop);
    if (!item.empty() && stop == item.c_str() + item.size()) {
      if (!std::isfinite(v)) throw DesignError(i_, "'" + item + "' is not finite");
      a.number = v;
    } else if (item.empty()) {
      throw DesignError(i_, "expected a number");
    } else if (const size_t read = static_cast<size_t>(stop - item.c_str());
               read > 0 && item[read] == '.' &&
               item.substr(0, read).find('.') != std::string::npos &&
               item.find_first_not_of("0123456789", read + 1) == std::string::npos &&
               std::isfinite(v)) {
      // A number with a second dot, "16.875.5": foton read the number up
      // to it (K1VISETMYT ETMY_BF_DAMP_L FM7, five notches stored at
      // 16.875 Hz and the like), and so does this, saying so.
      Note(
          fmt::format("a number with a second dot, '{}', is read as {}, as foton reads it "
                      "(the text from the second dot on dropped)",
                      item, item.substr(0, read)));
      a.number = v;
    } else {
      a.number = Named(item, i_);
    }
    i_ = end;
  }

  // An argument that is not a plain number, read through `names`.
  double Named(const std::string& item, size_t at) const {
    if (!names_)
      throw DesignError(at,
                        "'" + item + "' is not a number (names are read in a diagram's Filter)");
    const double v = names_(item);  // its own errors name the diagram's line
    if (!std::isfinite(v)) throw DesignError(at, "'" + item + "' is not finite");
    return v;
  }

  // A function given more arguments than it reads is refused: an argument
  // quietly dropped is a filter the user did not write.
  static void AtMost(const std::vector<Arg>& a, size_t n, const std::string& f,
                     const std::string& usage) {
    if (a.size() > n)
      throw DesignError(a[n].at,
                        "too many arguments: " + f + usage + " takes at most " + std::to_string(n));
  }
  // An optional string argument (a plane, a format): absent gives `fallback`.
  static std::string Text(const std::vector<Arg>& a, size_t i, const std::string& fallback,
                          const std::string& what) {
    if (i >= a.size()) return fallback;
    if (a[i].kind != Arg::kString) throw DesignError(a[i].at, "expected " + what);
    return a[i].text;
  }

  static double Want(const std::vector<Arg>& a, size_t i, const std::string& f, size_t at) {
    if (i >= a.size())
      throw DesignError(at, f + "(...) needs at least " + std::to_string(i + 1) + " arguments");
    if (a[i].kind != Arg::kNumber) throw DesignError(a[i].at, "expected a number");
    return a[i].number;
  }

  // The roots of c0·s^n + c1·s^(n−1) + … (real coefficients, leading zeros
  // dropped); the leading coefficient multiplies (numerator) or divides
  // (denominator) *gain.
  static std::vector<Complex> PolynomialRoots(const std::vector<Complex>& raw, size_t at,
                                              double* gain, bool numerator) {
    std::vector<double> c;
    for (const Complex& v : raw) {
      if (v.imag() != 0) throw DesignError(at, "polynomial coefficients must be real");
      if (!c.empty() || v.real() != 0) c.push_back(v.real());
    }
    if (c.empty()) throw DesignError(at, "a polynomial needs a coefficient that is not 0");
    // Foton's modules hold 10 sections of 2 poles each; a degree far past
    // that is a mistake, and its companion matrix would take O(n³) to solve.
    constexpr size_t kMaxDegree = 64;
    if (c.size() > kMaxDegree + 1)
      throw DesignError(at, "a polynomial of degree " + std::to_string(c.size() - 1) +
                                ": at most " + std::to_string(kMaxDegree));
    *gain = numerator ? *gain * c[0] : *gain / c[0];
    const int n = static_cast<int>(c.size()) - 1;
    std::vector<Complex> roots;
    if (n == 0) return roots;
    // The eigenvalues of the companion matrix.
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) m(0, j) = -c[j + 1] / c[0];
    for (int i = 1; i < n; ++i) m(i, i - 1) = 1;
    const Eigen::VectorXcd e = Eigen::EigenSolver<Eigen::MatrixXd>(m, false).eigenvalues();
    for (int i = 0; i < n; ++i) {
      Complex r = e(i);
      if (std::fabs(r.imag()) <= 1e-12 * std::abs(r)) r = r.real();
      roots.push_back(r);
    }
    // Conjugates exactly paired, as the design needs them.
    for (Complex& r : roots)
      if (r.imag() < 0) {
        for (const Complex& q : roots)
          if (q.imag() > 0 && std::abs(q - std::conj(r)) <= 1e-9 * std::abs(r)) r = std::conj(q);
      }
    return roots;
  }

  // Jacobi elliptic functions by descending Landen transformations
  // (A. V. Oppenheim's students' classic; here as in S. J. Orfanidis,
  // "Lecture notes on elliptic filter design", 2006): the moduli k_n.
  static std::vector<double> Landen(double k) {
    std::vector<double> v;
    for (int n = 0; n < 8; ++n) {
      k = std::pow(k / (1 + std::sqrt(1 - k * k)), 2);
      v.push_back(k);
    }
    return v;
  }
  // cd(uK, k) and sn(uK, k), u in units of the quarter period K.
  static Complex Cde(Complex u, double k) {
    const auto v = Landen(k);
    Complex w = std::cos(u * M_PI / 2.0);
    for (auto n = v.rbegin(); n != v.rend(); ++n) w = (1 + *n) * w / (1.0 + *n * w * w);
    return w;
  }
  static Complex Sne(Complex u, double k) {
    const auto v = Landen(k);
    Complex w = std::sin(u * M_PI / 2.0);
    for (auto n = v.rbegin(); n != v.rend(); ++n) w = (1 + *n) * w / (1.0 + *n * w * w);
    return w;
  }
  // The inverse of Sne (its principal value).
  static Complex Asne(Complex w, double k) {
    const auto v = Landen(k);
    for (size_t n = 0; n < v.size(); ++n) {
      const double prev = n == 0 ? k : v[n - 1];
      w = w / (1.0 + std::sqrt(1.0 - w * w * prev * prev)) * 2.0 / (1 + v[n]);
    }
    return 2.0 / M_PI * std::asin(w);
  }
  // The selectivity k of an order-N elliptic filter of discrimination k1.
  static double EllipticDegree(int n, double k1) {
    const double k1p = std::sqrt(1 - k1 * k1);
    double kp = std::pow(k1p, n);
    for (int i = 1; i <= n / 2; ++i) kp *= std::pow(Sne((2.0 * i - 1) / n, k1p).real(), 4);
    return std::sqrt(1 - kp * kp);
  }

  // butter, cheby1, cheby2 and ellip: the analog low-pass prototype with
  // its edge at 1 rad/s, unity (or the ripple's floor) at DC,
  //   butter(type, N, f1[, f2])            maximally flat, −3 dB at the edge
  //   cheby1(type, N, rp, f1[, f2])        equiripple passband of rp dB
  //   cheby2(type, N, as, f1[, f2])        flat passband, as dB from the edge on
  //   ellip(type, N, rp, as, f1[, f2])     both
  // (gain at DC 1, or 10^(−rp/20) for an even order with passband ripple),
  // moved to its band by the classic substitutions
  //   LowPass  s → s/w1           HighPass s → w1/s
  //   BandPass s → (s² + w0²)/(B·s)   BandStop s → B·s/(s² + w0²)
  // (w0² = w1·w2, B = w2 − w1; N is the prototype's order, a band filter has
  // 2N poles), on edges prewarped to c·tan(w/c), c = 2·rate, so that the
  // bilinear transform puts each edge exactly where it was asked for. The
  // other factors of a design are prewarped root by root (Bilinear), so the
  // roots are stored here already unwarped by that rule: the product then
  // comes out right.
  // What a classic design says: its band and edges (Hz), and its order.
  struct Band {
    std::string type;
    bool high, pass, stop;
    int n;
    double edge, edge2;
  };
  Band ClassicBand(const std::string& f, const std::vector<Arg>& a, size_t at) const {
    auto text = [&](size_t i) {
      if (i >= a.size() || a[i].kind != Arg::kString)
        throw DesignError(at, f + " needs a type first: \"LowPass\", \"HighPass\", "
                                  "\"BandPass\" or \"BandStop\"");
      std::string t;
      for (char c : a[i].text) t += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return t;
    };
    const std::string type = text(0);
    const bool high = type == "highpass", pass = type == "bandpass", stop = type == "bandstop";
    if (type != "lowpass" && !high && !pass && !stop)
      throw DesignError(a[0].at, f + ": type '" + a[0].text +
                                     "' is not one of LowPass, HighPass, BandPass, BandStop");
    const double order = Want(a, 1, f, at);
    if (order < 1 || order > 20 || order != std::floor(order))
      throw DesignError(a[1].at, "the order must be a whole number from 1 to 20");
    const int n = static_cast<int>(order);
    const size_t edge_arg = f == "butter" ? 2 : f == "ellip" ? 4 : 3;
    const double edge = Want(a, edge_arg, f, at);
    if (!(edge > 0)) throw DesignError(a[edge_arg].at, "the frequency must be positive");
    double edge2 = 0;
    if (pass || stop) {
      edge2 = Want(a, edge_arg + 1, f, at);
      if (!(edge2 > edge))
        throw DesignError(a[edge_arg + 1].at,
                          "the upper edge must be above the lower one (" + type + ")");
    } else if (a.size() > edge_arg + 1 &&
               (a[edge_arg + 1].kind != Arg::kNumber || a[edge_arg + 1].number != 0)) {
      // An unused second edge of 0 is what a dialog may write; any other
      // value would be dropped.
      throw DesignError(a[edge_arg + 1].at,
                        "a " + a[0].text +
                            " design has one edge frequency; a second is for BandPass or BandStop");
    }
    AtMost(a, edge_arg + 2, f,
           f == "butter"   ? "(type, order, f1[, f2])"
           : f == "ellip"  ? "(type, order, ripple, attenuation, f1[, f2])"
           : f == "cheby1" ? "(type, order, ripple, f1[, f2])"
                           : "(type, order, attenuation, f1[, f2])");
    if (rate_ > 0 && std::max(edge, edge2) >= rate_ / 2)
      throw DesignError(a[edge_arg].at, "the edge is not below Nyquist");

    return {type, high, pass, stop, n, edge, edge2};
  }

  // The normalized analog prototype's roots and its DC gain.
  void Prototype(const std::string& f, const std::vector<Arg>& a, size_t at, int n,
                 std::vector<Complex>* zeros_out, std::vector<Complex>* poles_out,
                 double* dc_out) const {
    std::vector<Complex>& zeros = *zeros_out;
    std::vector<Complex>& poles = *poles_out;
    double& dc = *dc_out;
    if (f == "butter") {
      for (int k = 1; k <= n; ++k)
        poles.push_back(std::polar(1.0, M_PI * (2.0 * k + n - 1) / (2 * n)));
    } else if (f == "cheby1" || f == "cheby2") {
      const double r = Want(a, 2, f, at);
      if (!(r > 0))
        throw DesignError(a[2].at, f == "cheby1" ? "the ripple (dB) must be positive"
                                                 : "the attenuation (dB) must be positive");
      const double eps = f == "cheby1" ? std::sqrt(std::pow(10.0, r / 10) - 1)
                                       : 1 / std::sqrt(std::pow(10.0, r / 10) - 1);
      const double mu = std::asinh(1 / eps) / n;
      for (int k = 1; k <= n; ++k) {
        const double th = M_PI * (2.0 * k - 1) / (2 * n);
        const Complex p(-std::sinh(mu) * std::sin(th), std::cosh(mu) * std::cos(th));
        if (f == "cheby1") {
          poles.push_back(p);
        } else {
          // Type II: the reciprocals of the type-I poles, zeros on the axis
          // at 1/cos θ (the middle one of an odd order is at infinity).
          poles.push_back(1.0 / p);
          if (2 * k - 1 != n) zeros.push_back(Complex(0, 1 / std::cos(th)));
        }
      }
      if (f == "cheby1" && n % 2 == 0) dc = 1 / std::sqrt(1 + eps * eps);
    } else {
      const double rp = Want(a, 2, f, at), rs = Want(a, 3, f, at);
      if (!(rp > 0)) throw DesignError(a[2].at, "the ripple (dB) must be positive");
      if (!(rs > rp)) throw DesignError(a[3].at, "the attenuation (dB) must exceed the ripple");
      const double ep = std::sqrt(std::pow(10.0, rp / 10) - 1);
      const double es = std::sqrt(std::pow(10.0, rs / 10) - 1);
      const double k = EllipticDegree(n, ep / es);
      const Complex v0 = Complex(0, -1) * Asne(Complex(0, 1 / ep), ep / es) / double(n);
      for (int i = 1; i <= n / 2; ++i) {
        const double u = (2.0 * i - 1) / n;
        const Complex z = Complex(0, 1) / (k * Cde(u, k));
        const Complex p = Complex(0, 1) * Cde(u - Complex(0, 1) * v0, k);
        zeros.push_back(Complex(0, std::abs(z.imag())));
        zeros.push_back(Complex(0, -std::abs(z.imag())));
        poles.push_back(Complex(p.real(), std::abs(p.imag())));
        poles.push_back(Complex(p.real(), -std::abs(p.imag())));
      }
      if (n % 2) poles.push_back(Complex((Complex(0, 1) * Sne(Complex(0, 1) * v0, k)).real(), 0));
      if (n % 2 == 0) dc = 1 / std::sqrt(1 + ep * ep);
    }
    for (Complex& p : poles)
      if (std::fabs(p.imag()) < 1e-14 * std::abs(p)) p = p.real();
    for (Complex& z : zeros)
      if (std::fabs(z.real()) < 1e-14 * std::abs(z)) z = Complex(0, z.imag());
  }

  // The prototype moved to the band's edges (prewarped), its gain set, and
  // stored unwarped.
  AnalogZpk Transform(const Band& band, const std::vector<Complex>& zeros,
                      const std::vector<Complex>& poles, double dc) const {
    const std::string& type = band.type;
    const bool high = band.high, pass = band.pass, stop = band.stop;
    const double edge = band.edge, edge2 = band.edge2;
    // The edges, prewarped.
    const double c = 2 * rate_;
    auto warp = [&](double hz) {
      const double w = kTwoPi * hz;
      return rate_ > 0 ? c * std::tan(w / c) : w;
    };
    const double w1 = warp(edge), w2 = pass || stop ? warp(edge2) : 0;
    const double w0 = std::sqrt(w1 * w2), bw = w2 - w1;
    AnalogZpk out;
    const size_t extra = poles.size() - zeros.size();  // prototype zeros at infinity
    auto map_root = [&](Complex r, std::vector<Complex>& into) {
      if (type == "lowpass") {
        into.push_back(w1 * r);
      } else if (high) {
        into.push_back(w1 / r);
      } else {
        // s² − q·s + w0² = 0 with q = r·B (pass) or B/r (stop)
        const Complex q = pass ? r * bw : bw / r;
        const Complex d = std::sqrt(q * q - 4.0 * w0 * w0);
        into.push_back((q + d) / 2.0);
        into.push_back((q - d) / 2.0);
      }
    };
    for (const Complex& z : zeros) map_root(z, out.zeros);
    for (const Complex& p : poles) map_root(p, out.poles);
    for (size_t j = 0; j < extra; ++j) {
      if (high) out.zeros.push_back(0.0);
      if (pass) out.zeros.push_back(0.0);
      if (stop) {
        out.zeros.push_back(Complex(0, w0));
        out.zeros.push_back(Complex(0, -w0));
      }
    }
    for (std::vector<Complex>* r : {&out.zeros, &out.poles})
      for (Complex& x : *r)
        if (std::fabs(x.imag()) < 1e-14 * std::abs(x)) x = x.real();
    // The gain: the filter at its reference point equals the prototype at
    // DC (LowPass and BandStop at s = 0, BandPass at s = i·w0, HighPass at
    // s = ∞).
    Complex k = dc;
    if (!high) {
      const Complex sref = pass ? Complex(0, w0) : Complex(0, 0);
      Complex h = 1;
      for (const Complex& z : out.zeros) h *= sref - z;
      for (const Complex& p : out.poles) h /= sref - p;
      k = dc / h;
    }
    // HighPass: s → w/s turns dc·Π(1 − s/z)/Π(1 − s/p) into the monic
    // dc·s^(np−nz)·Π(s − w/z)/Π(s − w/p), so k = dc (H → dc as s → ∞).
    out.gain = k.real();
    if (rate_ > 0) {
      // Stored unwarped: Bilinear moves each root r of magnitude m0 to
      // m = c·tan(m0/c) and scales the gain by m/m0 per pole, m0/m per zero.
      double gain_scale = 1;
      auto unwarp = [&](std::vector<Complex>& roots, bool zero) {
        for (Complex& r : roots) {
          const double m = std::abs(r);
          if (m == 0) continue;
          const double m0 = c * std::atan(m / c);
          r *= m0 / m;
          gain_scale = zero ? gain_scale * (m / m0) : gain_scale / (m / m0);
        }
      };
      unwarp(out.zeros, true);
      unwarp(out.poles, false);
      out.gain *= gain_scale;
    }
    return out;
  }

  AnalogZpk Classic(const std::string& f, const std::vector<Arg>& a, size_t at) const {
    const Band band = ClassicBand(f, a, at);
    std::vector<Complex> zeros, poles;
    double dc = 1;
    Prototype(f, a, at, band.n, &zeros, &poles, &dc);
    return Transform(band, zeros, poles, dc);
  }

  // A pair of roots at f Hz with quality factor Q (s-plane, left half).
  static std::vector<Complex> PairAt(double f, double q) {
    const double w = kTwoPi * f;
    const double re = -w / (2 * q);
    const double disc = 1 - 1 / (4 * q * q);
    if (disc >= 0) return {Complex(re, w * std::sqrt(disc)), Complex(re, -w * std::sqrt(disc))};
    return {Complex(re + w * std::sqrt(-disc)), Complex(re - w * std::sqrt(-disc))};
  }

  // Foton's notch(f, Q, d): two pairs at f, unity at DC and at high
  // frequencies, −d dB at f. The poles' Q is
  //   Q_p = (Q/2)·√(1 − 2·10^(−d/10))·(8Q² − 2)/(8Q² − 1)
  // and the zeros' Q_z = Q_p·10^(d/20). Read from foton's own coefficients
  // (real filter files: 3 significant figures of Q from 0.5 to 15, depths
  // 10–40 dB, all exact to 1e-10); the −3 dB width of the notch is then
  // close to 2f/Q. resgain(f, Q, h) is its inverse: 1/notch(f, Q, h).
  static AnalogZpk Notch(double fr, double q, double db, const std::vector<Arg>& a) {
    if (!(q > 0.5)) throw DesignError(a[1].at, "Q must be above 0.5");
    const double d2 = std::pow(10.0, -db / 10);  // the depth, as a power ratio
    if (!(db > 10 * std::log10(2.0)))
      throw DesignError(a[2].at, "the depth (dB) must be above 3.01 dB (10·log10 2)");
    const double qp = q / 2 * std::sqrt(1 - 2 * d2) * (8 * q * q - 2) / (8 * q * q - 1);
    AnalogZpk z;
    z.poles = PairAt(fr, qp);
    z.zeros = PairAt(fr, qp / std::sqrt(d2));
    return z;
  }

  static std::string Lower(const std::string& t) {
    std::string out;
    for (char ch : t) out += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return out;
  }

  // sos(g, [c…], format): foton's own section form, digital at the filter's
  // rate. After the overall gain g come groups of four per section,
  //   "s" (standard, the default): b1, b2, a1, a2;
  //   "o" (online, the order of a filter file's lines): a1, a2, b1, b2;
  // each section (1 + b1/z + b2/z²)/(1 + a1/z + a2/z²) (foton's Python
  // binding, iir2z, documents both orders). The sections enter a product
  // as roots: each z-plane root goes back through the bilinear transform
  // and foton's prewarp, so that discretizing the product gives these
  // sections again; a zero at z = −1 is a zero at s = ∞.
  struct Quad {  // one section: (1 + b1/z + b2/z²)/(1 + a1/z + a2/z²)
    double b1, b2, a1, a2;
  };

  // The roots of z² + p1·z + p0 as s-plane roots of `z` (zeros or poles),
  // through the bilinear transform and foton's prewarp, undone; `at` the
  // coefficients' place in the design.
  void SectionRoots(double p1, double p0, bool zero, size_t at, AnalogZpk* z) const {
    const double k = 2 * rate_;
    const double disc = p1 * p1 - 4 * p0;
    Complex r[2];
    if (disc >= 0) {
      const double q = -0.5 * (p1 + std::copysign(std::sqrt(disc), p1));
      r[0] = q;
      r[1] = q != 0 ? p0 / q : 0.0;
    } else {
      r[0] = Complex(-p1 / 2, std::sqrt(-disc) / 2);
      r[1] = std::conj(r[0]);
    }
    for (Complex root : r) {
      if (std::abs(root + 1.0) <= 1e-13) {
        if (zero) continue;  // a zero at s = ∞
        throw DesignError(at, "an sos section has a pole at z = −1");
      }
      // A pole on the unit circle (an integrator, z = 1) or outside it
      // is designed as foton designs and stores it (ISI feed-forward
      // files hold both); outside, it is said.
      if (!zero && std::abs(root) > 1 + 1e-12)
        Note(
            fmt::format("an sos section has a pole at |z| = {:.9g}, outside the unit circle: "
                        "the filter is unstable, as written",
                        std::abs(root)));
      Complex s = k * (root - 1.0) / (root + 1.0);
      const double m = std::abs(s);
      if (m > 0) s *= k * std::atan(m / k) / m;  // undo foton's prewarp
      (zero ? z->zeros : z->poles).push_back(s);
    }
  }

  // The gain that makes the roots, discretized as foton does, give the
  // sections' value where the sections are largest among a few frequencies.
  double SectionsGain(const std::vector<Quad>& sections, const AnalogZpk& z, size_t at) const {
    auto digital = [&](double hz) {
      const Complex zi = std::polar(1.0, -kTwoPi * hz / rate_);
      Complex h = 1;
      for (const Quad& q : sections)
        h *= (1.0 + q.b1 * zi + q.b2 * zi * zi) / (1.0 + q.a1 * zi + q.a2 * zi * zi);
      return h;
    };
    double best = 0, at_hz = 0;
    for (double frac : {0.001, 0.013, 0.07, 0.19, 0.31, 0.43}) {
      const double m = std::abs(digital(frac * rate_));
      if (std::isfinite(m) && m > best) best = m, at_hz = frac * rate_;
    }
    if (!(best > 0)) throw DesignError(at, "the sos sections are zero everywhere");
    return (digital(at_hz) / Bilinear(z, rate_).Response(at_hz, rate_)).real();
  }

  AnalogZpk Sos(const std::vector<Arg>& a, size_t at) const {
    AtMost(a, 3, "sos", "(gain, [coefficients][, \"s\" or \"o\"])");
    if (rate_ <= 0)
      throw DesignError(at, "sos(...) is digital: it is read at a filter's sampling rate");
    const double g = Want(a, 0, "sos", at);
    if (a.size() < 2 || a[1].kind != Arg::kList)
      throw DesignError(at, "sos needs (gain, [coefficients][, format])");
    const std::string format = Lower(Text(a, 2, "s", "the format, quoted: \"s\" or \"o\""));
    if (format != "s" && format != "o")
      throw DesignError(a[2].at,
                        "the format of sos is \"s\" (b1, b2, a1, a2) or \"o\" (a1, "
                        "a2, b1, b2)");
    const std::vector<Complex>& c = a[1].list;
    if (c.empty() || c.size() % 4)
      throw DesignError(a[1].at,
                        fmt::format("sos needs four coefficients per section; {} given", c.size()));
    std::vector<Quad> sections;
    for (size_t i = 0; i < c.size(); i += 4) {
      for (size_t j = i; j < i + 4; ++j)
        if (c[j].imag() != 0) throw DesignError(a[1].at, "sos coefficients must be real");
      const double v0 = c[i].real(), v1 = c[i + 1].real(), v2 = c[i + 2].real(),
                   v3 = c[i + 3].real();
      sections.push_back(format == "s" ? Quad{v0, v1, v2, v3} : Quad{v2, v3, v0, v1});
    }
    AnalogZpk z;
    for (const Quad& q : sections) {
      SectionRoots(q.b1, q.b2, true, a[1].at, &z);
      SectionRoots(q.a1, q.a2, false, a[1].at, &z);
    }
    z.gain = g * SectionsGain(sections, z, a[1].at);
    return z;
  }

  static AnalogZpk Invert(AnalogZpk z) {
    std::swap(z.poles, z.zeros);
    z.gain = 1 / z.gain;
    return z;
  }

  AnalogZpk Rpoly(const std::vector<Arg>& a, size_t at) {
    // rpoly([n0;n1;…],[d0;d1;…],k): k·(n0·s^N + n1·s^(N−1) + …)/(d0·s^M + …),
    // coefficients of powers of s (rad/s), highest first.
    if (a.size() < 3 || a[0].kind != Arg::kList || a[1].kind != Arg::kList)
      throw DesignError(at, "rpoly needs ([numerator], [denominator], gain)");
    AtMost(a, 3, "rpoly", "([numerator], [denominator], gain)");
    AnalogZpk z;
    double lead = Want(a, 2, "rpoly", at);
    z.zeros = PolynomialRoots(a[0].list, a[0].at, &lead, true);
    z.poles = PolynomialRoots(a[1].list, a[1].at, &lead, false);
    z.gain = lead;
    return z;
  }

  AnalogZpk Zpk(const std::vector<Arg>& a, size_t at) {
    if (a.size() < 3 || a[0].kind != Arg::kList || a[1].kind != Arg::kList)
      throw DesignError(at, "zpk needs ([zeros], [poles], gain[, \"plane\"])");
    AtMost(a, 4, "zpk", "([zeros], [poles], gain[, plane])");
    const std::string plane = Text(a, 3, "s", "the plane, quoted: \"s\", \"f\" or \"n\"");
    return ZpkFromRoots(a[0].list, a[1].list, Want(a, 2, "zpk", at), plane);
  }

  AnalogZpk Gain(const std::vector<Arg>& a, size_t at) {
    AtMost(a, 2, "gain", "(g[, \"dB\" or \"scalar\"])");
    double g = Want(a, 0, "gain", at);
    const std::string format = Text(a, 1, "scalar", "the format, quoted: \"dB\" or \"scalar\"");
    const std::string lower = Lower(format);
    if (lower == "db")
      g = std::pow(10.0, g / 20);
    else if (lower != "scalar")
      throw DesignError(a[1].at,
                        "the gain's format is \"dB\" or \"scalar\", not \"" + format + "\"");
    if (format != "dB" && format != "scalar")  // foton reads the unit in either case
      Note(fmt::format("gain's format \"{}\" is read as \"{}\"", format,
                       lower == "db" ? "dB" : "scalar"));
    AnalogZpk z;
    z.gain = g;
    return z;
  }

  AnalogZpk PoleOrZero(const std::string& f, const std::vector<Arg>& a, size_t at) {
    AtMost(a, 3, f, "(f[, gain[, plane]])");
    const double fr = Want(a, 0, f, at);
    const double g = a.size() > 1 ? Want(a, 1, f, at) : 1.0;
    const std::string plane = Text(a, 2, "n", "the plane, quoted: \"s\", \"f\" or \"n\"");
    std::vector<Complex> root{fr};
    return f == "pole" ? ZpkFromRoots({}, root, g, plane) : ZpkFromRoots(root, {}, g, plane);
  }

  AnalogZpk Pair(const std::string& f, const std::vector<Arg>& a, size_t at) {
    AtMost(a, 4, f, "(f, Q[, gain[, \"n\"]])");
    const double fr = Want(a, 0, f, at), q = Want(a, 1, f, at);
    if (!(q > 0)) throw DesignError(a[1].at, "Q must be positive");
    const double g = a.size() > 2 ? Want(a, 2, f, at) : 1.0;
    if (Text(a, 3, "n", "the plane, quoted: \"s\", \"f\" or \"n\"") != "n")
      throw DesignError(a[3].at, f + " is read in the normalized plane \"n\" only (the "
                                     "gain at DC); write another plane's pair with zpk");
    AnalogZpk z;
    (f == "pole2" ? z.poles : z.zeros) = PairAt(fr, q);
    const double w2 = std::pow(kTwoPi * fr, 2);
    z.gain = g * (f == "pole2" ? w2 : 1 / w2);  // g at DC
    return z;
  }

  AnalogZpk Comb(const std::vector<Arg>& a, size_t at) {
    // comb(f0, Q, amp, N) with amp < 0 (teeth of depth −amp dB) is foton's
    // product notch(f0, Q, −amp) notch(2·f0, Q, −amp) … notch(N·f0, Q, −amp):
    // one tooth per harmonic, the same Q for every one. Read from foton's
    // stored coefficients (381 sections of 15 real designs, alone and in
    // products, at 2048 and 16384 Hz, to 1e-9; ../shared/foton.md).
    // Nothing shows what amp ≥ 0 or a missing N means: refused, saying so.
    AtMost(a, 4, "comb", "(f0, Q, amp, N)");
    if (a.size() < 4)
      throw DesignError(at,
                        "comb is read as comb(f0, Q, amp, N), all four given (what foton "
                        "does with fewer has not been established)");
    const double f0 = Want(a, 0, "comb", at), q = Want(a, 1, "comb", at),
                 amp = Want(a, 2, "comb", at);
    const double n = Want(a, 3, "comb", at);
    if (!(f0 > 0)) throw DesignError(a[0].at, "the fundamental frequency must be positive");
    if (!(amp < 0))
      throw DesignError(a[2].at,
                        "comb is read with amp < 0 only (teeth of depth −amp dB); "
                        "what foton does with amp ≥ 0 has not been established");
    if (!(n >= 1 && n <= 1000 && n == std::floor(n)))
      throw DesignError(a[3].at,
                        "the number of harmonics N must be a whole number from 1 "
                        "to 1000");
    if (rate_ > 0 && !(n * f0 < rate_ / 2))
      throw DesignError(a[3].at,
                        "the comb's last tooth, N·f0, must be below the Nyquist "
                        "frequency (what foton does there has not been "
                        "established)");
    AnalogZpk z;
    for (int k = 1; k <= static_cast<int>(n); ++k) z.Append(Notch(k * f0, q, -amp, a));
    return z;
  }

  AnalogZpk Resonance(const std::string& f, const std::vector<Arg>& a, size_t at) {
    AtMost(a, 3, f, f == "notch" ? "(f, Q, depth)" : "(f, Q, height)");
    const double fr = Want(a, 0, f, at), q = Want(a, 1, f, at), db = Want(a, 2, f, at);
    if (!(fr > 0)) throw DesignError(a[0].at, "the frequency must be positive");
    return f == "notch" ? Notch(fr, q, db, a) : Invert(Notch(fr, q, db, a));
  }

  AnalogZpk Call(const std::string& f, const std::vector<Arg>& a, size_t at) {
    try {
      if (f == "butter" || f == "cheby1" || f == "cheby2" || f == "ellip") return Classic(f, a, at);
      if (f == "rpoly") return Rpoly(a, at);
      if (f == "sos") return Sos(a, at);
      if (f == "zpk") return Zpk(a, at);
      if (f == "gain") return Gain(a, at);
      if (f == "pole" || f == "zero") return PoleOrZero(f, a, at);
      if (f == "pole2" || f == "zero2") return Pair(f, a, at);
      if (f == "comb") return Comb(a, at);
      if (f == "resgain" || f == "notch") return Resonance(f, a, at);
    } catch (const std::invalid_argument& e) {
      throw DesignError(at, e.what());
    }
    throw DesignError(
        at, "unknown design function '" + f +
                "' (known: zpk, sos, rpoly, gain, pole, zero, pole2, zero2, resgain, notch, comb, "
                "butter, cheby1, cheby2, ellip)");
  }

  void Note(const std::string& text) const {
    if (notes_) notes_->push_back(text);
  }

  const std::string& s_;
  double rate_;  // 0: not known (the design stays analog)
  const DesignNames& names_;
  std::vector<std::string>* notes_;
  size_t i_ = 0;
};

}  // namespace

AnalogZpk ParseDesign(const std::string& text, double rate, const DesignNames& names,
                      std::vector<std::string>* notes) {
  return DesignParser(text, rate, names, notes).Parse();
}

}  // namespace e2e
