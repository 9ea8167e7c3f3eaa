// RigidBody: the suspended mirror of the seed document, linear and small-angle
// (eqs. 26–34 with the forces of eqs. 69–71).
//
//   inputs   x_sp [m], yaw_sp [rad]        suspension point
//            F_x [N], tau_pitch, tau_yaw [N·m]   applied forces and torques
//            F_load [N], tau_yaw_load [N·m]      what a body hanging from this
//                                                one applies at its attachment
//            pitch_sp [rad], tau_pitch_load [N·m]  the suspension point's pitch
//                                                (k_pitch), the load's pitch torque
//   outputs  x [m], pitch [rad], yaw [rad]  (no feedthrough)
//            F_sp [N], tau_yaw_sp [N·m]     what the wires apply to the
//                                           suspension point (read x_sp, yaw_sp)
//            x_low [m]                      the load's attachment point, x + d_load·θ
//            tau_pitch_sp [N·m]             k_pitch·(θ − θ_sp), on the suspension point
//   states   x, pitch, yaw, x_dot, pitch_dot, yaw_dot
//
//   ẍ + γx·ẋ + ωx²·x = ωx²·(x_sp + b·θ) + (F_x + F_load)/m           eq. (69)
//   θ̈ + γθ·θ̇ + ωθ²·θ = ωθ²/(l + b)·(x − x_sp) − κ·θ − k_pitch·(θ − θ_sp)/I_pitch
//                       + (τ_pitch + d_load·F_load + τ_pitch_load)/I_pitch   eq. (70)
//   φ̈ + γφ·φ̇ + ωφ²·φ = ωφ²·φ_sp + (τ_yaw + τ_yaw_load)/I_yaw         eq. (71)
//
//   ωx² = λ·g/l,  ωθ² = λ·m·g·b·(l + b)/(I_pitch·l),  ωφ² = λ·m·g·R1·R2/(I_yaw·l)
//   λ = 1 + m_load/m (the wires carry the load too),  κ = m_load·g·d_load/I_pitch
//                                                           eqs. (29)–(31)
//
// With T = (m + m_load)·g the wires' tension and α = (x − b·θ − x_sp)/l
// their angle, the wires pull the suspension point with F_sp = T·α and
// twist it with τ_yaw_sp = T·R1·R2/l·(φ − φ_sp). A body hangs from another
// by two connections: upper.x_low → lower.x_sp, lower.F_sp → upper.F_load
// (yaw and pitch alike: upper.yaw → lower.yaw_sp, lower.tau_yaw_sp →
// upper.tau_yaw_load; upper.pitch → lower.pitch_sp, lower.tau_pitch_sp →
// upper.tau_pitch_load), with upper.m_load the mass below it. k_pitch is
// the pitch stiffness of wires that stretch, clamped apart along the beam
// (front and back): a torsion spring between the body and the one it hangs
// from (0 for the seed model's single loop). The model then steps
// the chain as one continuous system (engine/model/Continuous.h).
//
// Continuous (Block::Continuous): alone, discretized exactly for inputs
// held over each step (zero-order hold): X_{k+1} = Ad·X_k + Bd·U_k with
// [Ad Bd; 0 I] = exp([A B; 0 0]·dt).
#pragma once

#include <Eigen/Dense>

#include "engine/core/Body.h"
#include "engine/core/Catalogue.h"
#include "engine/core/Continuous.h"

namespace e2e {

struct MirrorParameters {
  double m, R, H, l, b, R1, R2;  // kg, m (Table 1 notation)
  double I_pitch, I_yaw;         // kg·m²
  double g = 9.81;
  double gamma_x = 0, gamma_pitch = 0, gamma_yaw = 0;  // 1/s
  double m_load = 0, d_load = 0;  // kg hanging below, m below the centre of mass
  double k_pitch = 0;             // N·m/rad to the suspension point's pitch

  // Tables 1 and 2; the moments of inertia from eq. (2).
  static MirrorParameters Preset(const std::string& name);  // "SOS" or "LOS"
  double omega_x2() const { return g / l; }
  double omega_pitch2() const { return m * g * b * (l + b) / (I_pitch * l); }
  double omega_yaw2() const { return m * g * R1 * R2 / (I_yaw * l); }
  double load_factor() const { return 1 + m_load / m; }  // λ: exactly 1 without a load
  double tension() const { return (m + m_load) * g; }
  // The continuous model dX/dt = A·X + B·U, Y = C·X + D·U.
  Eigen::Matrix<double, 6, 6> A() const;
  Eigen::Matrix<double, 6, 9> B() const;
  Eigen::Matrix<double, 7, 6> C() const;
  Eigen::Matrix<double, 7, 9> D() const;
};

// Constants: Ad (column-major), Bd (column-major), then T/l, b, T·R1·R2/l,
// d_load and k_pitch for the reactions.
class RigidBody final : public Bodied<RigidBody> {
 public:
  using StateVector = Eigen::Matrix<double, 6, 1>;
  static constexpr int kInputs = 9, kBd = 36, kReactions = 36 + 6 * kInputs;
  RigidBody(const MirrorParameters& p, double rate, const StateVector& initial);
  void Initialize(const Frame& f) const override;
  // x, pitch, yaw; F_sp, tau_yaw_sp, x_low, tau_pitch_sp (where read).
  template <class E>
  E2E_INLINE void Out(E& e) const {
    using T = typename E::T;
    T x[3], k[5], out[4];
    for (int r = 0; r < 3; ++r) e.out(r, x[r] = e.x(r));
    if (!(e.read(3) || e.read(4) || e.read(5) || e.read(6))) return;
    for (int i = 0; i < 5; ++i) k[i] = T{} + e.k(kReactions + i);
    Reactions<T>(x, e.in(0), e.in(1), e.in(7), k, out);
    for (int r = 0; r < 4; ++r) e.out(3 + r, out[r]);
  }
  // x⁺ = Ad·x + Bd·u: each row's sums over the columns in order (Ad·x from
  // the first product, Bd·u from 0), the two then added; open inputs skipped
  // (mostly the chaining ones). Column by column, so that the six rows are
  // independent operations (the compiler's vectors in the scalar engine).
  // Yaw does not couple to x and pitch (eqs. 69–71): where the hold keeps
  // that (its other entries exactly 0, checked when built: `split_`), the
  // terms between the two parts are skipped — 34 products where 60 were,
  // for a mirror driven at its suspension point and by its three coils;
  // the same numbers (a sum with a term 0·x left out differs at most in
  // the sign of a zero).
  template <class E>
  E2E_INLINE void Next(E& e) const {
    if (split_)
      NextOf<true>(e);
    else
      NextOf<false>(e);
  }
  std::vector<long> Structure() const { return {split_}; }
  std::string Describe() const override;
  const ContinuousForm* Continuous() const override { return continuous_.get(); }

  const MirrorParameters& parameters() const { return p_; }
  // The exact hold x⁺ = Ad·x + Bd·u over one step: the body's constants.
  Eigen::Map<const Eigen::Matrix<double, 6, 6>> Ad() const {
    return Eigen::Map<const Eigen::Matrix<double, 6, 6>>(constants().data());
  }
  Eigen::Map<const Eigen::Matrix<double, 6, 9>> Bd() const {
    return Eigen::Map<const Eigen::Matrix<double, 6, 9>>(constants().data() + kBd);
  }

  // The outputs F_sp, tau_yaw_sp, x_low and tau_pitch_sp from the state and
  // the suspension point (x_sp, yaw_sp, pitch_sp), for doubles and for lanes
  // alike (one expression: bit for bit the same). k: T/l, b, T·R1·R2/l,
  // d_load, k_pitch.
  template <class T>
  E2E_INLINE static void Reactions(const T* x, T x_sp, T yaw_sp, T pitch_sp, const T* k, T* out) {
    out[0] = k[0] * ((x[0] - k[1] * x[1]) - x_sp);
    out[1] = k[2] * (x[2] - yaw_sp);
    out[2] = x[0] + k[3] * x[1];
    out[3] = k[4] * (x[1] - pitch_sp);
  }

 private:
  // Whether state or input j drives row i: yaw and its rate (states 2, 5;
  // inputs yaw_sp, tau_yaw, tau_yaw_load) apart from the rest.
  static constexpr bool Yaw(int state) { return state == 2 || state == 5; }
  static constexpr bool YawInput(int input) { return input == 1 || input == 4 || input == 6; }
  template <bool kSplit, class E>
  E2E_INLINE void NextOf(E& e) const {
    using T = typename E::T;
    T s[6], q[6];
    for (int j = 0; j < 6; ++j) {
      const T xj = e.x(j);
      for (int i = 0; i < 6; ++i) {
        if (kSplit && Yaw(i) != Yaw(j)) continue;
        const bool first = kSplit ? j == (Yaw(i) ? 2 : 0) : j == 0;
        s[i] = first ? e.k(6 * j + i) * xj : s[i] + e.k(6 * j + i) * xj;
      }
    }
    for (int i = 0; i < 6; ++i) q[i] = T{};
    for (int j = 0; j < kInputs; ++j) {
      if (e.open(j)) continue;
      const T u = e.in(j);
      for (int i = 0; i < 6; ++i) {
        if (kSplit && Yaw(i) != YawInput(j)) continue;
        q[i] = q[i] + e.k(kBd + 6 * j + i) * u;
      }
    }
    for (int i = 0; i < 6; ++i) e.set_x(i, s[i] + q[i]);
  }

  MirrorParameters p_;
  StateVector initial_;
  bool split_ = false;
  std::shared_ptr<const ContinuousForm> continuous_;
};

}  // namespace e2e
