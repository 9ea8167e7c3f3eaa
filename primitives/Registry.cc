// The primitive catalogue: one explicit table, sorted by type name. The
// loader validates parameters against it and `e2esim list` prints it.
#include "engine/Registry.h"

#include <algorithm>

#include "primitives/Primitives.h"

namespace e2e {

namespace {

ParamSpec Num(std::string name, std::string def, std::string unit, std::string doc) {
  return {std::move(name), ParamKind::Number, std::move(def),
          std::move(unit), std::move(doc),    false};
}
ParamSpec Int(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamKind::Integer, std::move(def), "", std::move(doc), false};
}
ParamSpec Text(std::string name, std::string def, std::string doc) {
  return {std::move(name), ParamKind::Text, std::move(def), "", std::move(doc), false};
}
ParamSpec Required(ParamSpec s) {
  s.required = true;
  return s;
}

// The ways to give a filter, shared by Filter and FilterBank.
std::vector<ParamSpec> FilterParams(bool with_roots) {
  std::vector<ParamSpec> p;
  if (with_roots) {
    p = {Text("zeros", "", "s-plane zeros in the units of plane; complex as a+bi with conjugate"),
         Text("poles", "", "s-plane poles, as zeros"),
         Num("gain", "1", "", "zpk gain (plane n: the DC gain)"),
         Text("plane", "n", "s (rad/s), f (Hz, gain as given) or n (Hz, DC-normalized)")};
  }
  std::vector<ParamSpec> rest = {
      {"sos", ParamKind::Matrix, "", "", "sections b0 b1 b2 a0 a1 a2; ...", false},
      Text("design", "", "foton design string, e.g. zpk([1],[10;10],1,\"n\")*gain(3)"),
      Text("foton", "", "CDS filter file"),
      Text("module", "", "filter module (bank) in the foton file"),
      Text("sections", "", "engaged sections of the module, e.g. \"1 2 5\" (FM1…FM10)"),
      Num("prewarp", "0", "Hz", "bilinear transform exact at this frequency (0: none)")};
  p.insert(p.end(), rest.begin(), rest.end());
  return p;
}

std::vector<ParamSpec> Concat(std::vector<ParamSpec> a, const std::vector<ParamSpec>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<PrimitiveInfo> MakeTable() {
  std::vector<PrimitiveInfo> t = {
      {"Constant", "out = value", {Num("value", "1", "", "the constant output")}, MakeConstant},
      {"Delay",
       "out[k] = in[k - samples]; no feedthrough (breaks feedback loops)",
       {Int("samples", "1", "delay in steps (≥ 1)"),
        Num("initial", "0", "", "output before the first input arrives")},
       MakeDelay},
      {"FileSource",
       "one CSV row per step; a run longer than the file is an error",
       {Required(Text("file", "", "CSV file, relative to the diagram file")),
        Required(Text("column", "", "header name or 1-based column index"))},
       MakeFileSource,
       {{"file", "-"}, {"column", "1"}}},
      {"Filter",
       "digital IIR filter: second-order sections in delta form",
       FilterParams(true),
       MakeFilter,
       {{"poles", "1"}}},
      {"FilterBank", "CDS filter module: out = clamp(gain·F(in + offset), ±limit)",
       Concat({Num("offset", "0", "", "added to the input"), Num("gain", "1", "", "output gain"),
               Num("limit", "0", "", "output limit (0: none)")},
              FilterParams(false)),
       MakeFilterBank},
      {"Gain", "out = k·in", {Required(Num("k", "", "", "the gain"))}, MakeGain, {{"k", "1"}}},
      {"Matrix",
       "out_i = Σ_j rows_ij·in_j",
       {Required({"rows", ParamKind::Matrix, "", "", "M rows of N entries, e.g. \"1 1 1; 1 -1 0\"",
                  true})},
       MakeMatrix,
       {{"rows", "1 1; 1 -1"}},
       "in1 … inN and out1 … outM, N and M from the shape of rows"},
      {"Product", "out = in1·in2", {}, MakeProduct},
      {"RigidBody",
       "the suspended mirror: x, pitch, yaw driven by the suspension point and forces "
       "(eqs. 69-71)",
       {Text("preset", "", "SOS or LOS: Tables 1 and 2"),
        Num("m", "", "kg", "mirror mass"),
        Num("R", "", "m", "mirror radius"),
        Num("H", "", "m", "mirror thickness"),
        Num("l", "", "m", "wire length"),
        Num("b", "", "m", "height of the wire clamps above the centre of mass"),
        Num("R1", "", "m", "half-separation of the wire clamps on the mirror (yaw)"),
        Num("R2", "", "m", "half-separation of the wires at the suspension point (yaw)"),
        Num("I_pitch", "", "kg·m²", "default I2 of eq. (2)"),
        Num("I_yaw", "", "kg·m²", "default I2 of eq. (2)"),
        Num("g", "9.81", "m/s²", ""),
        Num("gamma_x", "0", "1/s", "viscous damping"),
        Num("gamma_pitch", "0", "1/s", ""),
        Num("gamma_yaw", "0", "1/s", ""),
        Num("x0", "0", "m", "initial state"),
        Num("pitch0", "0", "rad", ""),
        Num("yaw0", "0", "rad", ""),
        Num("x_dot0", "0", "m/s", ""),
        Num("pitch_dot0", "0", "rad/s", ""),
        Num("yaw_dot0", "0", "rad/s", "")},
       MakeRigidBody,
       {{"preset", "SOS"}}},
      {"SeismicNoise",
       "Gaussian ground motion whose ASD follows a target, from fmin to rate/4",
       {Text("asd", "", "points \"f1:a1 f2:a2 …\" (Hz:units/√Hz), log-log, flat beyond the ends"),
        Text("asd_file", "", "CSV with columns f, asd"),
        Text("model", "", "NLNM or NHNM: Peterson's low/high noise models, in displacement"),
        Num("scale", "1", "", "multiplies the target ASD"),
        Int("seed", "0", "stream seed; --seed adds to it"),
        Num("fmin", "1e-3", "Hz", "below fmin the target is held flat")},
       MakeSeismicNoise,
       {{"model", "NLNM"}}},
      {"Sine",
       "out = offset + amplitude·sin(2π·frequency·t + phase)",
       {Num("amplitude", "1", "", ""), Required(Num("frequency", "", "Hz", "")),
        Num("phase", "0", "rad", ""), Num("offset", "0", "", "")},
       MakeSine,
       {{"frequency", "1"}}},
      {"Step",
       "out = before for t < time, after for t ≥ time",
       {Num("time", "0", "s", ""), Num("before", "0", "", ""), Num("after", "1", "", "")},
       MakeStep},
      {"Sum",
       "out = Σ ±in_j, one sign per input",
       {Text("signs", "++", "one + or - per input; N is its length")},
       MakeSum,
       {},
       "in1 … inN, N = length of signs"},
      {"WhiteNoise",
       "independent Gaussian samples of standard deviation sigma",
       {Num("sigma", "1", "", "standard deviation"),
        Int("seed", "0", "stream seed; --seed adds to it")},
       MakeWhiteNoise},
  };
  std::sort(t.begin(), t.end(), [](const auto& a, const auto& b) { return a.type < b.type; });
  return t;
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(a[i - 1]) == std::tolower(b[j - 1]);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

const std::vector<PrimitiveInfo>& Primitives() {
  static const std::vector<PrimitiveInfo> table = MakeTable();
  return table;
}

const PrimitiveInfo* FindPrimitive(const std::string& type) {
  for (const auto& p : Primitives())
    if (p.type == type) return &p;
  return nullptr;
}

std::string NearestName(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = EditDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best;
}

}  // namespace e2e
