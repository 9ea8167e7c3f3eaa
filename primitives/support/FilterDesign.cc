#include "primitives/support/FilterDesign.h"

#include <fmt/format.h>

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

Cascade BilinearScaled(const AnalogZpk& zpk, double rate, double prewarp_hz, double log10_scale) {
  if (zpk.zeros.size() > zpk.poles.size())
    throw std::invalid_argument("more zeros than poles: the filter is not proper");
  double c = 2 * rate;
  AnalogZpk warped;
  if (prewarp_hz > 0) {
    const double w = kTwoPi * prewarp_hz;
    if (prewarp_hz >= rate / 2) throw std::invalid_argument("prewarp must be below Nyquist");
    c = w / std::tan(w / (2 * rate));
  } else if (prewarp_hz == kPrewarpEachRoot) {
    // Foton's rule: each root keeps its angle and moves to the magnitude
    // whose image under s = 2·rate·(z − 1)/(z + 1) is its own frequency,
    // |s| → 2·rate·tan(|s|/(2·rate)); the gain moves with the roots so that
    // the value at DC stays. Roots at or beyond Nyquist cannot be warped.
    warped = zpk;
    double scale = 1;
    auto warp = [&](std::vector<Complex>& roots, bool zero) {
      for (Complex& r : roots) {
        const double m = std::abs(r);
        if (m == 0) continue;
        if (m / c >= M_PI / 2)
          throw std::invalid_argument(
              fmt::format("a {} at {:g} Hz is at or above Nyquist ({:g} Hz)",
                          zero ? "zero" : "pole", m / kTwoPi, rate / 2));
        const double f = c * std::tan(m / c) / m;
        r *= f;
        scale = zero ? scale / f : scale * f;
      }
    };
    warp(warped.zeros, true);
    warp(warped.poles, false);
    warped.gain *= scale;
    return BilinearScaled(warped, rate, kPrewarpNone, log10_scale);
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
    // Many roots far from 1 rad/s: the products leave the range of a double
    // on the way. The same gain, summed in logarithms.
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
    k = std::pow(10.0, lg) * phase;
    if (!std::isfinite(k.real()))
      throw std::invalid_argument("the filter's gain is out of the range of a double");
  }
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
  // Split at the last sign that is not an exponent's.
  size_t split = std::string::npos;
  for (size_t i = 1; i < t.size(); ++i)
    if ((t[i] == '+' || t[i] == '-') && t[i - 1] != 'e' && t[i - 1] != 'E') split = i;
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
  if (!number(re_text, &re) || !number(sign + im_text, &im)) return false;
  *value = Complex(re, im);
  return true;
}

namespace {

// A recursive-descent reader of foton design strings.
class DesignParser {
 public:
  explicit DesignParser(const std::string& s) : s_(s) {}

  AnalogZpk Parse() {
    AnalogZpk out = Term();
    Space();
    // Factors multiply, with or without '*': zpk(...)gain(2) as foton writes it.
    while (i_ < s_.size() &&
           (s_[i_] == '*' || std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) {
      if (s_[i_] == '*') ++i_;
      out.Append(Term());
      Space();
    }
    if (i_ != s_.size()) throw DesignError(i_, "expected '*' or the end of the design");
    return out;
  }

 private:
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
        args.push_back(Argument());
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
        Complex c;
        if (!item.empty() && !ParseComplex(item, &c))
          throw DesignError(at, "'" + item + "' is not a number");
        if (!item.empty()) a.list.push_back(c);
        Space();
        if (i_ < s_.size() && (s_[i_] == ';' || s_[i_] == ',')) ++i_;
      }
    } else {
      a.kind = Arg::kNumber;
      a.number = Number();
    }
    return a;
  }

  static double Want(const std::vector<Arg>& a, size_t i, const std::string& f, size_t at) {
    if (i >= a.size())
      throw DesignError(at, f + "(...) needs at least " + std::to_string(i + 1) + " arguments");
    if (a[i].kind != Arg::kNumber) throw DesignError(a[i].at, "expected a number");
    return a[i].number;
  }

  // A pair of roots at f Hz with quality factor Q (s-plane, left half).
  static std::vector<Complex> PairAt(double f, double q) {
    const double w = kTwoPi * f;
    const double re = -w / (2 * q);
    const double disc = 1 - 1 / (4 * q * q);
    if (disc >= 0) return {Complex(re, w * std::sqrt(disc)), Complex(re, -w * std::sqrt(disc))};
    return {Complex(re + w * std::sqrt(-disc)), Complex(re - w * std::sqrt(-disc))};
  }

  AnalogZpk Call(const std::string& f, const std::vector<Arg>& a, size_t at) {
    try {
      if (f == "zpk") {
        if (a.size() < 3 || a[0].kind != Arg::kList || a[1].kind != Arg::kList)
          throw DesignError(at, "zpk needs ([zeros], [poles], gain[, \"plane\"])");
        const std::string plane = a.size() > 3 && a[3].kind == Arg::kString ? a[3].text : "s";
        return ZpkFromRoots(a[0].list, a[1].list, Want(a, 2, f, at), plane);
      }
      if (f == "gain") {
        double g = Want(a, 0, f, at);
        if (a.size() > 1 && a[1].kind == Arg::kString && a[1].text == "dB")
          g = std::pow(10.0, g / 20);
        AnalogZpk z;
        z.gain = g;
        return z;
      }
      if (f == "pole" || f == "zero") {
        const double fr = Want(a, 0, f, at);
        const double g = a.size() > 1 ? Want(a, 1, f, at) : 1.0;
        const std::string plane = a.size() > 2 && a[2].kind == Arg::kString ? a[2].text : "n";
        std::vector<Complex> root{fr};
        return f == "pole" ? ZpkFromRoots({}, root, g, plane) : ZpkFromRoots(root, {}, g, plane);
      }
      if (f == "pole2" || f == "zero2") {
        const double fr = Want(a, 0, f, at), q = Want(a, 1, f, at);
        if (!(q > 0)) throw DesignError(a[1].at, "Q must be positive");
        AnalogZpk z;
        (f == "pole2" ? z.poles : z.zeros) = PairAt(fr, q);
        const double w2 = std::pow(kTwoPi * fr, 2);
        z.gain = f == "pole2" ? w2 : 1 / w2;  // unity at DC
        return z;
      }
      if (f == "resgain" || f == "notch") {
        const double fr = Want(a, 0, f, at), q = Want(a, 1, f, at), db = Want(a, 2, f, at);
        if (!(q > 0)) throw DesignError(a[1].at, "Q must be positive");
        if (!(fr > 0)) throw DesignError(a[0].at, "the frequency must be positive");
        if (f == "notch" && !(db > 0))
          throw DesignError(a[2].at, "the depth (dB) must be positive");
        // At f the response is 10^(±dB/20): zeros with Q_z = Q_p / gain.
        const double g = std::pow(10.0, (f == "notch" ? -db : db) / 20);
        AnalogZpk z;
        z.poles = PairAt(fr, q);
        z.zeros = PairAt(fr, q / g);
        return z;
      }
    } catch (const std::invalid_argument& e) {
      throw DesignError(at, e.what());
    }
    throw DesignError(at, "unknown design function '" + f +
                              "' (known: zpk, gain, pole, zero, pole2, zero2, resgain, notch)");
  }

  const std::string& s_;
  size_t i_ = 0;
};

}  // namespace

AnalogZpk ParseDesign(const std::string& text) { return DesignParser(text).Parse(); }

}  // namespace e2e
