#pragma once
// Forward-mode automatic differentiation with fixed-size storage (no heap): first-order jets for the
// constraint Jacobian, second-order jets (value, gradient, packed lower-triangular Hessian) for the
// Hessian of the Lagrangian. Only the handful of operations the RK4 defect needs are provided.
#include <array>
#include <cmath>
#include <cstddef>

namespace fsvf::guidance::ad {

/// Index of (i, j), j <= i, in a packed lower triangle.
constexpr std::size_t Tri(std::size_t i, std::size_t j) { return i * (i + 1) / 2 + j; }

/// Value and gradient over N independent variables.
template <std::size_t N>
struct Jet1 {
  double v = 0.0;
  std::array<double, N> g{};

  static Jet1 Var(double value, std::size_t i) {
    Jet1 r;
    r.v = value;
    r.g[i] = 1.0;
    return r;
  }
  static Jet1 Const(double value) {
    Jet1 r;
    r.v = value;
    return r;
  }
};

template <std::size_t N>
inline Jet1<N> operator+(const Jet1<N>& a, const Jet1<N>& b) {
  Jet1<N> r;
  r.v = a.v + b.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  return r;
}
template <std::size_t N>
inline Jet1<N> operator-(const Jet1<N>& a, const Jet1<N>& b) {
  Jet1<N> r;
  r.v = a.v - b.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  return r;
}
template <std::size_t N>
inline Jet1<N> operator*(const Jet1<N>& a, const Jet1<N>& b) {
  Jet1<N> r;
  r.v = a.v * b.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  return r;
}
template <std::size_t N>
inline Jet1<N> operator*(double s, const Jet1<N>& a) {
  Jet1<N> r;
  r.v = s * a.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = s * a.g[i];
  return r;
}
template <std::size_t N>
inline Jet1<N> operator+(double s, const Jet1<N>& a) {
  Jet1<N> r = a;
  r.v += s;
  return r;
}
/// Applies a scalar function with value f0 and derivatives f1, f2 at a.v (f2 unused at first order).
template <std::size_t N>
inline Jet1<N> Chain(const Jet1<N>& a, double f0, double f1, double /*f2*/) {
  Jet1<N> r;
  r.v = f0;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = f1 * a.g[i];
  return r;
}

/// Value, gradient and packed lower-triangular Hessian over N independent variables.
template <std::size_t N>
struct Jet2 {
  static constexpr std::size_t kTri = N * (N + 1) / 2;
  double v = 0.0;
  std::array<double, N> g{};
  std::array<double, kTri> h{};

  static Jet2 Var(double value, std::size_t i) {
    Jet2 r;
    r.v = value;
    r.g[i] = 1.0;
    return r;
  }
  static Jet2 Const(double value) {
    Jet2 r;
    r.v = value;
    return r;
  }
};

template <std::size_t N>
inline Jet2<N> operator+(const Jet2<N>& a, const Jet2<N>& b) {
  Jet2<N> r;
  r.v = a.v + b.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  for (std::size_t k = 0; k < Jet2<N>::kTri; ++k) r.h[k] = a.h[k] + b.h[k];
  return r;
}
template <std::size_t N>
inline Jet2<N> operator-(const Jet2<N>& a, const Jet2<N>& b) {
  Jet2<N> r;
  r.v = a.v - b.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  for (std::size_t k = 0; k < Jet2<N>::kTri; ++k) r.h[k] = a.h[k] - b.h[k];
  return r;
}
template <std::size_t N>
inline Jet2<N> operator*(const Jet2<N>& a, const Jet2<N>& b) {
  Jet2<N> r;
  r.v = a.v * b.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  std::size_t k = 0;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j <= i; ++j, ++k) {
      r.h[k] = a.v * b.h[k] + b.v * a.h[k] + a.g[i] * b.g[j] + a.g[j] * b.g[i];
    }
  }
  return r;
}
template <std::size_t N>
inline Jet2<N> operator*(double s, const Jet2<N>& a) {
  Jet2<N> r;
  r.v = s * a.v;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = s * a.g[i];
  for (std::size_t k = 0; k < Jet2<N>::kTri; ++k) r.h[k] = s * a.h[k];
  return r;
}
template <std::size_t N>
inline Jet2<N> operator+(double s, const Jet2<N>& a) {
  Jet2<N> r = a;
  r.v += s;
  return r;
}
/// f(a) for a scalar function with value f0, first derivative f1 and second derivative f2 at a.v.
template <std::size_t N>
inline Jet2<N> Chain(const Jet2<N>& a, double f0, double f1, double f2) {
  Jet2<N> r;
  r.v = f0;
  for (std::size_t i = 0; i < N; ++i) r.g[i] = f1 * a.g[i];
  std::size_t k = 0;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::size_t j = 0; j <= i; ++j, ++k) r.h[k] = f1 * a.h[k] + f2 * a.g[i] * a.g[j];
  }
  return r;
}

// Scalar functions shared by double and jets.
inline double Sqrt(double a) { return std::sqrt(a); }
inline double Inv(double a) { return 1.0 / a; }
template <class J>
inline J Sqrt(const J& a) {
  const double s = std::sqrt(a.v);
  return Chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}
template <class J>
inline J Inv(const J& a) {
  const double i = 1.0 / a.v;
  return Chain(a, i, -i * i, 2.0 * i * i * i);
}

}  // namespace fsvf::guidance::ad
