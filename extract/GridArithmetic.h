#pragma once
// Exact arithmetic on integer-grid maps. Map coordinates are converted once to fixed
// point (integers in units of 1/scale grid cells, scale a power of two), so grid
// automorphisms (quarter turns + integer shifts) are exact and orientation tests,
// done in 128-bit integers, decide every predicate correctly (QEx's requirement,
// without a floating-point filter).
#include <cstdint>

namespace quadcage::extract {

using Fixed = std::int64_t;

struct FixedPoint {
  Fixed u = 0, v = 0;
  friend bool operator==(const FixedPoint& a, const FixedPoint& b) { return a.u == b.u && a.v == b.v; }
  friend bool operator!=(const FixedPoint& a, const FixedPoint& b) { return !(a == b); }
  friend FixedPoint operator+(const FixedPoint& a, const FixedPoint& b) { return {a.u + b.u, a.v + b.v}; }
  friend FixedPoint operator-(const FixedPoint& a, const FixedPoint& b) { return {a.u - b.u, a.v - b.v}; }
};

// Sign of the cross product a x b (> 0: b is counter-clockwise of a).
inline int crossSign(const FixedPoint& a, const FixedPoint& b) {
  __int128 c = static_cast<__int128>(a.u) * b.v - static_cast<__int128>(a.v) * b.u;
  return (c > 0) - (c < 0);
}
inline __int128 dot(const FixedPoint& a, const FixedPoint& b) {
  return static_cast<__int128>(a.u) * b.u + static_cast<__int128>(a.v) * b.v;
}
// orient2d(a, b, c) > 0 when a, b, c are counter-clockwise.
inline int orient(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c) { return crossSign(b - a, c - a); }

// R^k: k quarter turns counter-clockwise, R(u, v) = (-v, u).
inline FixedPoint rotate(const FixedPoint& p, int k) {
  switch (((k % 4) + 4) % 4) {
    case 0: return p;
    case 1: return {-p.v, p.u};
    case 2: return {-p.u, -p.v};
    default: return {p.v, -p.u};
  }
}

// A grid automorphism x -> R^rotation x + translation (translation in fixed units).
struct Transition {
  int rotation = 0;
  FixedPoint translation;
  FixedPoint apply(const FixedPoint& p) const { return rotate(p, rotation) + translation; }
  FixedPoint applyToDirection(const FixedPoint& d) const { return rotate(d, rotation); }
  bool isIdentity() const { return rotation % 4 == 0 && translation.u == 0 && translation.v == 0; }
  // (this after first)(x) = this(first(x)).
  Transition after(const Transition& first) const {
    return {(rotation + first.rotation) & 3, rotate(first.translation, rotation) + translation};
  }
  Transition inverse() const {
    FixedPoint t = rotate(translation, -rotation);
    return {(4 - (rotation & 3)) & 3, {-t.u, -t.v}};
  }
};

}  // namespace quadcage::extract
