#include "primitives/RigidBody.h"

#include <fmt/format.h>

#include <unsupported/Eigen/MatrixFunctions>

namespace e2e {

MirrorParameters MirrorParameters::Preset(const std::string& name) {
  MirrorParameters p;
  if (name == "LOS") {  // Large Optics Suspension
    p.m = 10.5, p.R = 0.125, p.H = 0.10, p.l = 0.442, p.b = 6.83e-3, p.R1 = 1.67e-2, p.R2 = 0.126;
  } else if (name == "SOS") {  // Small Optics Suspension
    p.m = 0.24, p.R = 0.038, p.H = 0.025, p.l = 0.248, p.b = 9.85e-4, p.R1 = 7.92e-3,
    p.R2 = 3.80e-2;
  } else {
    throw std::invalid_argument("unknown preset '" + name + "' (SOS or LOS)");
  }
  p.I_pitch = p.I_yaw = p.m * (3 * p.R * p.R + p.H * p.H) / 12;  // eq. (2)
  return p;
}

Eigen::Matrix<double, 6, 6> MirrorParameters::A() const {
  // λ = 1 without a load: the products below are then the seed's exactly.
  const double lf = load_factor();
  const double wx2 = omega_x2() * lf, wt2 = omega_pitch2() * lf, wp2 = omega_yaw2() * lf;
  const double kappa = m_load * g * d_load / I_pitch;
  Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
  a(0, 3) = a(1, 4) = a(2, 5) = 1;
  a(3, 0) = -wx2, a(3, 1) = wx2 * b, a(3, 3) = -gamma_x;                // eq. (69)
  a(4, 0) = wt2 / (l + b), a(4, 1) = -wt2 - kappa - k_pitch / I_pitch;  // eq. (70)
  a(4, 4) = -gamma_pitch;
  a(5, 2) = -wp2, a(5, 5) = -gamma_yaw;  // eq. (71)
  return a;
}

Eigen::Matrix<double, 6, 9> MirrorParameters::B() const {
  const double lf = load_factor();
  Eigen::Matrix<double, 6, 9> bm = Eigen::Matrix<double, 6, 9>::Zero();
  bm(3, 0) = omega_x2() * lf;                   // x_sp
  bm(4, 0) = -(omega_pitch2() * lf) / (l + b);  // x_sp
  bm(5, 1) = omega_yaw2() * lf;                 // yaw_sp
  bm(3, 2) = 1 / m;                             // F_x
  bm(4, 3) = 1 / I_pitch;                       // tau_pitch
  bm(5, 4) = 1 / I_yaw;                         // tau_yaw
  bm(3, 5) = 1 / m;                             // F_load, at d_load below the centre
  bm(4, 5) = d_load / I_pitch;
  bm(5, 6) = 1 / I_yaw;          // tau_yaw_load
  bm(4, 7) = k_pitch / I_pitch;  // pitch_sp
  bm(4, 8) = 1 / I_pitch;        // tau_pitch_load
  return bm;
}

Eigen::Matrix<double, 7, 6> MirrorParameters::C() const {
  Eigen::Matrix<double, 7, 6> c = Eigen::Matrix<double, 7, 6>::Zero();
  c(0, 0) = c(1, 1) = c(2, 2) = 1;
  const double kf = tension() / l, ky = tension() * R1 * R2 / l;
  c(3, 0) = kf, c(3, 1) = -kf * b;  // F_sp
  c(4, 2) = ky;                     // tau_yaw_sp
  c(5, 0) = 1, c(5, 1) = d_load;    // x_low
  c(6, 1) = k_pitch;                // tau_pitch_sp
  return c;
}

Eigen::Matrix<double, 7, 9> MirrorParameters::D() const {
  Eigen::Matrix<double, 7, 9> d = Eigen::Matrix<double, 7, 9>::Zero();
  d(3, 0) = -tension() / l;
  d(4, 1) = -tension() * R1 * R2 / l;
  d(6, 7) = -k_pitch;
  return d;
}

namespace {
Signature MirrorSignature() {
  Signature s;
  s.In("x_sp", "m").In("yaw_sp", "rad").In("F_x", "N").In("tau_pitch", "N·m").In("tau_yaw", "N·m");
  // What a body hanging from this one applies, and the suspension point's
  // pitch: open unless stages are chained.
  s.OptionalIn("F_load", "N").OptionalIn("tau_yaw_load", "N·m");
  s.OptionalIn("pitch_sp", "rad").OptionalIn("tau_pitch_load", "N·m");
  s.Out("x", "m", Through::None)
      .Out("pitch", "rad", Through::None)
      .Out("yaw", "rad", Through::None)
      .Out("F_sp", "N", std::vector<int>{0})
      .Out("tau_yaw_sp", "N·m", std::vector<int>{1})
      .Out("x_low", "m", Through::None)
      .Out("tau_pitch_sp", "N·m", std::vector<int>{7});
  for (const char* n : {"x", "pitch", "yaw", "x_dot", "pitch_dot", "yaw_dot"}) s.State(n);
  return s.Linear();
}
}  // namespace

RigidBody::RigidBody(const MirrorParameters& p, double rate, const StateVector& initial)
    : Bodied(MirrorSignature()), p_(p), initial_(initial) {
  // Zero-order hold: exp of the augmented matrix over one step, for the
  // five inputs of the seed model; F_load acts as F_x plus d_load·tau_pitch,
  // tau_yaw_load as tau_yaw, pitch_sp as k_pitch·tau_pitch and
  // tau_pitch_load as tau_pitch, so their columns follow from those.
  const Eigen::Matrix<double, 6, 9> b = p.B();
  Eigen::Matrix<double, 11, 11> aug = Eigen::Matrix<double, 11, 11>::Zero();
  aug.topLeftCorner<6, 6>() = p.A();
  aug.topRightCorner<6, 5>() = b.leftCols<5>();
  const Eigen::Matrix<double, 11, 11> e = (aug / rate).exp();
  const Eigen::Matrix<double, 6, 6> ad = e.topLeftCorner<6, 6>();
  Eigen::Matrix<double, 6, 9> bd;
  bd.leftCols<5>() = e.topRightCorner<6, 5>();
  bd.col(5) = bd.col(2) + p.d_load * bd.col(3);
  bd.col(6) = bd.col(4);
  bd.col(7) = p.k_pitch * bd.col(3);
  bd.col(8) = bd.col(3);
  auto form = std::make_shared<ContinuousForm>();
  form->a = p.A();
  form->b = b;
  form->c = p.C();
  form->d = p.D();
  continuous_ = std::move(form);
  std::vector<double> k;
  for (int j = 0; j < 6; ++j)
    for (int i = 0; i < 6; ++i) k.push_back(ad(i, j));
  for (int j = 0; j < kInputs; ++j)
    for (int i = 0; i < 6; ++i) k.push_back(bd(i, j));
  k.insert(k.end(), {p.tension() / p.l, p.b, p.tension() * p.R1 * p.R2 / p.l, p.d_load, p.k_pitch});
  SetConstants(k);
  split_ = true;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j)
      if (Yaw(i) != Yaw(j) && ad(i, j) != 0) split_ = false;
    for (int j = 0; j < kInputs; ++j)
      if (Yaw(i) != YawInput(j) && bd(i, j) != 0) split_ = false;
  }
}

void RigidBody::Initialize(const Frame& f) const {
  Eigen::Map<StateVector> state(f.x);
  state = initial_;
}

std::string RigidBody::Describe() const {
  const double f = 1 / (2 * M_PI);
  return fmt::format(
      "natural frequencies (eqs. 29-31): x {:.4f} Hz, pitch {:.4f} Hz, yaw {:.4f} Hz; "
      "I_pitch {:.4g} kg·m², I_yaw {:.4g} kg·m²",
      f * std::sqrt(p_.omega_x2()), f * std::sqrt(p_.omega_pitch2()),
      f * std::sqrt(p_.omega_yaw2()), p_.I_pitch, p_.I_yaw);
}

namespace {

std::unique_ptr<Block> Build(const Params& p, const BuildContext& c) {
  MirrorParameters mp;
  const bool preset = p.Given("preset");
  if (preset) mp = MirrorParameters::Preset(p.Text("preset"));
  struct Field {
    const char* name;
    double* value;
  };
  const Field geometry[] = {{"m", &mp.m}, {"R", &mp.R},   {"H", &mp.H},  {"l", &mp.l},
                            {"b", &mp.b}, {"R1", &mp.R1}, {"R2", &mp.R2}};
  // R and H serve only the default moments of inertia (eq. 2): a body
  // given both I_pitch and I_yaw needs neither.
  const bool inertia = p.Given("I_pitch") && p.Given("I_yaw");
  auto needed = [&](const std::string& name) { return !inertia || (name != "R" && name != "H"); };
  if (!preset && inertia) mp.R = mp.H = 0;
  for (const Field& f : geometry) {
    if (p.Given(f.name))
      *f.value = p.Number(f.name);
    else if (!preset && needed(f.name))
      throw ParamError(f.name, fmt::format("give preset=\"SOS\" or \"LOS\", or every one of m, R, "
                                           "H, l, b, R1, R2 ({} is missing; R and H may be left "
                                           "out when I_pitch and I_yaw are given)",
                                           f.name));
  }
  // Each value lies in its declared range; R also gives the default moments
  // of inertia, which need R > 0.
  if (needed("R") && !(mp.R > 0))
    throw ParamError("R",
                     "R must be positive for the moments of inertia of eq. (2) (or give "
                     "I_pitch and I_yaw)");
  if (mp.b >= mp.l)
    throw ParamError("b", fmt::format("b = {} m must be smaller than l = {} m (the model is for "
                                      "b ≪ l)",
                                      mp.b, mp.l));
  const double i2 = mp.m * (3 * mp.R * mp.R + mp.H * mp.H) / 12;  // eq. (2)
  mp.I_pitch = p.Given("I_pitch") ? p.Number("I_pitch") : i2;
  mp.I_yaw = p.Given("I_yaw") ? p.Number("I_yaw") : i2;
  mp.g = p.Number("g");
  mp.m_load = p.Number("m_load");
  mp.d_load = p.Number("d_load");
  mp.k_pitch = p.Number("k_pitch");
  mp.gamma_x = p.Number("gamma_x");
  mp.gamma_pitch = p.Number("gamma_pitch");
  mp.gamma_yaw = p.Number("gamma_yaw");
  RigidBody::StateVector x0;
  x0 << p.Number("x0"), p.Number("pitch0"), p.Number("yaw0"), p.Number("x_dot0"),
      p.Number("pitch_dot0"), p.Number("yaw_dot0");
  return std::make_unique<RigidBody>(mp, c.rate, x0);
}

}  // namespace

extern const PrimitiveType kRigidBody{
    "RigidBody",
    "the suspended mirror: x, pitch, yaw driven by the suspension point and forces "
    "(eqs. 69-71)",
    {Text("preset", "", "SOS or LOS: Tables 1 and 2").OneOf({"SOS", "LOS"}),
     Num("m", "", "kg", "mirror mass").In("(0, inf)"),
     Num("R", "", "m", "mirror radius").In("[0, inf)"),
     Num("H", "", "m", "mirror thickness").In("[0, inf)"),
     Num("l", "", "m", "wire length").In("(0, inf)"),
     Num("b", "", "m", "height of the wire clamps above the centre of mass").In("[0, inf)"),
     Num("R1", "", "m", "half-separation of the wire clamps on the mirror (yaw)").In("(0, inf)"),
     Num("R2", "", "m", "half-separation of the wires at the suspension point (yaw)")
         .In("(0, inf)"),
     Num("I_pitch", "", "kg·m²", "default I2 of eq. (2)").In("(0, inf)"),
     Num("I_yaw", "", "kg·m²", "default I2 of eq. (2)").In("(0, inf)"),
     Num("g", "9.81", "m/s²", "").In("(0, inf)"),
     Num("m_load", "0", "kg",
         "the mass hanging from this body (a lower stage): its wires carry it too")
         .In("[0, inf)"),
     Num("d_load", "0", "m", "depth below the centre of mass where the load hangs (x_low, F_load)")
         .In("[0, inf)"),
     Num("k_pitch", "0", "N·m/rad",
         "pitch stiffness to the suspension point (stretching wires clamped apart along the beam)")
         .In("[0, inf)"),
     Num("gamma_x", "0", "1/s", "viscous damping").In("[0, inf)"),
     Num("gamma_pitch", "0", "1/s", "").In("[0, inf)"),
     Num("gamma_yaw", "0", "1/s", "").In("[0, inf)"),
     Num("x0", "0", "m", "initial state"),
     Num("pitch0", "0", "rad", ""),
     Num("yaw0", "0", "rad", ""),
     Num("x_dot0", "0", "m/s", ""),
     Num("pitch_dot0", "0", "rad/s", ""),
     Num("yaw_dot0", "0", "rad/s", "")},
    Build,
    {{"preset", "SOS"}}};

}  // namespace e2e
