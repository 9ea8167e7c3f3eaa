// Complex numbers over a body's number type (engine/core/Body.h): a double,
// lanes of doubles, or a Dual, so that the fields of light are written once
// for the scalar engine, batches and exact Jacobians. The operations are
// the textbook ones, in one order for every type.
#pragma once

#include "engine/core/Number.h"

namespace e2e {

template <class T>
struct Phasor {
  T re{}, im{};
};

template <class T>
E2E_INLINE Phasor<T> operator+(Phasor<T> a, Phasor<T> b) {
  return {a.re + b.re, a.im + b.im};
}
template <class T>
E2E_INLINE Phasor<T> operator-(Phasor<T> a, Phasor<T> b) {
  return {a.re - b.re, a.im - b.im};
}
template <class T>
E2E_INLINE Phasor<T> operator*(Phasor<T> a, Phasor<T> b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
// A real factor (a constant or a value) times a phasor.
template <class T, class S>
E2E_INLINE Phasor<T> Scale(S s, Phasor<T> a) {
  return {s * a.re, s * a.im};
}
template <class T>
E2E_INLINE Phasor<T> Conj(Phasor<T> a) {
  return {a.re, -a.im};
}
template <class T>
E2E_INLINE T Norm(Phasor<T> a) {
  return a.re * a.re + a.im * a.im;
}
template <class T>
E2E_INLINE Phasor<T> operator/(Phasor<T> a, Phasor<T> b) {
  const T n = Norm(b);
  const Phasor<T> p = a * Conj(b);
  return {p.re / n, p.im / n};
}
// m·e^{iθ}.
template <class T, class S>
E2E_INLINE Phasor<T> Polar(S m, T theta) {
  return {m * Cos(theta), m * Sin(theta)};
}

}  // namespace e2e
