// Two robots per SSE2 register: lane 0 is one robot, lane 1 the next. The products and dots below
// sum in the order Eigen 3.4 uses for the same fixed-size expressions (col-major lazy products:
// ((a0 x0 + a1 x1) + a2 x2) + a3 x3 per row; dot products of four: (x0 y0 + x2 y2) + (x1 y1 +
// x3 y3); B^T x is a dot per row), with no FMA (the build has no -march), so each lane gets the
// bits the scalar kernel gets for its robot (tests/lib/test_kernel_lanes.cpp holds them equal).
#pragma once

#include <emmintrin.h>

namespace concord::lanes {

using Lane = __m128d;

inline Lane Load(const double* p) { return _mm_load_pd(p); }  // p 16-byte aligned
inline Lane Set1(double v) { return _mm_set1_pd(v); }
// +, - and * on Lane are GCC's vector operations (addpd, subpd, mulpd: IEEE, lane by lane).
inline Lane Neg(Lane a) { return _mm_xor_pd(a, _mm_set1_pd(-0.0)); }  // -a, as the scalar unary minus

// [a0, a1], [b0, b1] (two robots' consecutive entries) <-> [a0, b0], [a1, b1] (entry by entry).
inline void Transpose(Lane a, Lane b, Lane& lo, Lane& hi) {
  lo = _mm_unpacklo_pd(a, b);
  hi = _mm_unpackhi_pd(a, b);
}

// Two robots' 4-vectors, robot-major at pa and pb, as four lanes (and back).
inline void Gather4(const double* pa, const double* pb, Lane v[4]) {
  Transpose(_mm_loadu_pd(pa), _mm_loadu_pd(pb), v[0], v[1]);
  Transpose(_mm_loadu_pd(pa + 2), _mm_loadu_pd(pb + 2), v[2], v[3]);
}
inline void Scatter4(const Lane v[4], double* pa, double* pb) {
  Lane a, b;
  Transpose(v[0], v[1], a, b);
  _mm_storeu_pd(pa, a);
  _mm_storeu_pd(pb, b);
  Transpose(v[2], v[3], a, b);
  _mm_storeu_pd(pa + 2, a);
  _mm_storeu_pd(pb + 2, b);
}

// r = M v for a col-major R x C matrix whose entry (i, j) is the lane M[i + R j].
template <int R, int C>
inline void MatVec(const Lane* M, const Lane* v, Lane* r) {
  for (int i = 0; i < R; ++i) {
    Lane s = M[i] * v[0];
    for (int j = 1; j < C; ++j) s = s + M[i + R * j] * v[j];
    r[i] = s;
  }
}
// The same with M's entries read from a lane-interleaved record (entry (i, j) at rec + 2 (i + R j)).
template <int R, int C>
inline void MatVecRec(const double* M, const Lane* v, Lane* r) {
  for (int i = 0; i < R; ++i) {
    Lane s = Load(M + 2 * i) * v[0];
    for (int j = 1; j < C; ++j) s = s + Load(M + 2 * (i + R * j)) * v[j];
    r[i] = s;
  }
}

inline Lane Dot4(const Lane* x, const Lane* y) { return (x[0] * y[0] + x[2] * y[2]) + (x[1] * y[1] + x[3] * y[3]); }
inline Lane Dot2(const Lane* x, const Lane* y) { return x[0] * y[0] + x[1] * y[1]; }

// r = B^T x for a col-major 4 x 2 B (entry (i, j) the lane B[i + 4 j]): a dot per column of B.
inline void TransposedMatVec42(const Lane* B, const Lane* x, Lane* r) {
  for (int j = 0; j < 2; ++j) r[j] = Dot4(B + 4 * j, x);
}

// Non-finite entries of v leave NaN in acc's lane (v - v is +0 for finite v, NaN otherwise; OR-ing
// +0 keeps acc, OR-ing a NaN's bits gives a NaN).
inline Lane AccumulateNonFinite(Lane acc, Lane v) { return _mm_or_pd(acc, _mm_sub_pd(v, v)); }
inline bool AllFinite(Lane acc) { return _mm_movemask_pd(_mm_cmpunord_pd(acc, acc)) == 0; }

}  // namespace concord::lanes
