#include "adjust/block_kernels.h"

#include <algorithm>
#include <cstddef>
#include <cstring>

namespace rtcal::adjust::internal {
namespace {

// The packs are GCC's vector extensions (Clang has them too): the compiler maps them to the
// target's registers, so the portable kernels need no intrinsics. Packs are only ever locals of
// the kernels, never arguments by value, so that no function's ABI depends on AVX.
typedef double Pack2 __attribute__((vector_size(16)));
typedef double Pack4 __attribute__((vector_size(32)));

// Everything below is inlined into the entry points at the end, so that each entry point's
// target (AVX2 or the default) compiles the whole kernel.
#define RTCAL_KERNEL inline __attribute__((always_inline))

template <typename Pack>
constexpr int kWidth = static_cast<int>(sizeof(Pack) / sizeof(double));

template <typename Pack>
RTCAL_KERNEL void Load(Pack* pack, const double* from) {
  std::memcpy(pack, from, sizeof(Pack));
}

template <typename Pack>
RTCAL_KERNEL void Store(double* to, const Pack& pack) {
  std::memcpy(to, &pack, sizeof(Pack));
}

// A packed panel's row of one group: two packs.
template <typename Pack>
RTCAL_KERNEL void LoadGroupRow(Pack* low, Pack* high, const double* row) {
  Load(low, row);
  Load(high, row + kWidth<Pack>);
}

template <typename Pack>
RTCAL_KERNEL void Splat(Pack* pack, double value) {
  *pack = Pack{};  // (the compiler sees no lane left unset)
  for (int lane = 0; lane < kWidth<Pack>; ++lane) (*pack)[lane] = value;
}

// The one kernel: target(i, j) ±= Σ_k x(i, k) s(j, k) over i < ni, j < nj, k < nk, in k's
// order, with x column-major (x(i, k) = x[k·ni + i]) and s(j, k) = s[j·sj + k·sk]. NI, NJ, NK > 0
// fix the sizes at compile time (the loops unroll, a column stays in registers); 0 takes the
// run-time size.
template <typename Pack, bool kSubtract, int NI, int NJ, int NK>
RTCAL_KERNEL void MultiplyAddSized(const double* __restrict__ x, int ni,
                                   const double* __restrict__ s, int sj, int sk, int nj, int nk,
                                   double* __restrict__ target, int stride) {
  if constexpr (NI > 0) ni = NI;
  if constexpr (NJ > 0) nj = NJ;
  if constexpr (NK > 0) nk = NK;
  for (int j = 0; j < nj; ++j) {
    double* column = target + static_cast<std::ptrdiff_t>(j) * stride;
    const double* sj_row = s + j * sj;
    int i = 0;
    for (; i + kWidth<Pack> <= ni; i += kWidth<Pack>) {
      Pack sum;
      Load(&sum, column + i);
      for (int k = 0; k < nk; ++k) {
        Pack xk;
        Pack sjk;
        Load(&xk, x + k * ni + i);
        Splat(&sjk, sj_row[k * sk]);
        if constexpr (kSubtract) {
          sum -= xk * sjk;
        } else {
          sum += xk * sjk;
        }
      }
      Store(column + i, sum);
    }
    for (; i < ni; ++i) {
      double sum = column[i];
      for (int k = 0; k < nk; ++k) {
        if constexpr (kSubtract) {
          sum -= x[k * ni + i] * sj_row[k * sk];
        } else {
          sum += x[k * ni + i] * sj_row[k * sk];
        }
      }
      column[i] = sum;
    }
  }
}

// The block sizes compiled: poses (6), BAL cameras (9), points (3) as ni × nj, with the inner
// size of the products made (an image point's 2 rows, a point's 3 coordinates).
constexpr int SizeKey(int ni, int nj) { return ni * 64 + nj; }
#define RTCAL_SIZE_PAIRS(F) F(3, 3) F(3, 6) F(3, 9) F(6, 3) F(6, 6) F(6, 9) F(9, 3) F(9, 6) F(9, 9)

template <typename Pack, bool kSubtract, int NK>
RTCAL_KERNEL void MultiplyAdd(const double* x, int ni, const double* s, int sj, int sk, int nj,
                              int nk, double* target, int stride) {
  if (nk == NK) {
    switch (SizeKey(ni, nj)) {
#define RTCAL_CASE(I, J) \
  case SizeKey(I, J):    \
    return MultiplyAddSized<Pack, kSubtract, I, J, NK>(x, ni, s, sj, sk, nj, nk, target, stride);
      RTCAL_SIZE_PAIRS(RTCAL_CASE)
#undef RTCAL_CASE
      default:
        break;
    }
  }
  MultiplyAddSized<Pack, kSubtract, 0, 0, 0>(x, ni, s, sj, sk, nj, nk, target, stride);
}

// a (rows × ca, row-major) is x with ni = ca; b(r, j) = b[j + r·cb].
template <typename Pack>
RTCAL_KERNEL void AddTransposedProductAny(const double* a, int ca, const double* b, int cb,
                                          int rows, double* target, int stride) {
  MultiplyAdd<Pack, false, 2>(a, ca, b, 1, cb, cb, rows, target, stride);
}

// w(j, k) = w[j + k·nb].
template <typename Pack>
RTCAL_KERNEL void SubtractProductAny(const double* y, int na, const double* w, int nb, int t,
                                     double* target, int stride) {
  MultiplyAdd<Pack, true, 3>(y, na, w, 1, nb, nb, t, target, stride);
}

// y(i, k) = 0 + Σ_l w(i, l) m(l, k): the kernel with s(k, l) = m[k·t + l], into a zeroed y (the
// plain loop's start, to the bit).
template <typename Pack>
RTCAL_KERNEL void ProductAny(const double* w, int na, const double* m, int t, double* y) {
  for (int i = 0; i < na * t; ++i) y[i] = 0.0;
  MultiplyAdd<Pack, false, 3>(w, na, m, t, 1, t, t, y, na);
}

#undef RTCAL_SIZE_PAIRS

// The panel product's register tile: kGroup rows (two packs) × kPanelColumns columns of
// accumulators, 8 registers, with two for the panel's packs and one for a broadcast.
template <typename Pack>
constexpr int kGroup = 2 * kWidth<Pack>;
constexpr int kPanelColumns = 4;

template <typename Pack>
RTCAL_KERNEL void PackPanelAny(const double* panel, int ld, int depth, int columns, int group_begin,
                               int group_end, double* packed) {
  constexpr int kRows = kGroup<Pack>;
  for (int g = group_begin; g < group_end; ++g) {
    double* out = packed + static_cast<std::ptrdiff_t>(g) * depth * kRows;
    for (int l = 0; l < kRows; ++l) {
      const int column = g * kRows + l;
      if (column >= columns) {
        for (int k = 0; k < depth; ++k) out[k * kRows + l] = 0.0;
        continue;
      }
      const double* in = panel + static_cast<std::ptrdiff_t>(column) * ld;
      for (int k = 0; k < depth; ++k) out[k * kRows + l] = in[k];
    }
  }
}

// Packs the groups as PackPanelAny, solves Uᵀ X = B in them by forward substitution (each row
// x_r = (b_r − Σ_{i<r} u(i, r) x_i) / u(r, r), the sum in i's order), and writes X back.
template <typename Pack>
RTCAL_KERNEL void SolvePanelAny(const double* u, int ldu, double* panel, int ld, int depth,
                                int columns, int group_begin, int group_end, double* packed) {
  constexpr int kW = kWidth<Pack>;
  constexpr int kRows = kGroup<Pack>;
  PackPanelAny<Pack>(panel, ld, depth, columns, group_begin, group_end, packed);
  for (int g = group_begin; g < group_end; ++g) {
    double* x = packed + static_cast<std::ptrdiff_t>(g) * depth * kRows;
    for (int r = 0; r < depth; ++r) {
      const double* u_r = u + static_cast<std::ptrdiff_t>(r) * ldu;  // u(i, r), i ≤ r
      Pack low;
      Pack high;
      LoadGroupRow(&low, &high, x + r * kRows);
      for (int i = 0; i < r; ++i) {
        Pack x_low;
        Pack x_high;
        Pack factor;
        LoadGroupRow(&x_low, &x_high, x + i * kRows);
        Splat(&factor, u_r[i]);
        low -= x_low * factor;
        high -= x_high * factor;
      }
      Pack diagonal;
      Splat(&diagonal, u_r[r]);
      Store(x + r * kRows, low / diagonal);
      Store(x + r * kRows + kW, high / diagonal);
    }
    for (int l = 0; l < kRows && g * kRows + l < columns; ++l) {
      double* out = panel + static_cast<std::ptrdiff_t>(g * kRows + l) * ld;
      for (int k = 0; k < depth; ++k) out[k] = x[k * kRows + l];
    }
  }
}

template <typename Pack>
RTCAL_KERNEL void SubtractPanelProductAny(const double* packed, const double* panel, int ld,
                                          int depth, int first, int columns, double* c, int ldc) {
  constexpr int kW = kWidth<Pack>;
  constexpr int kRows = kGroup<Pack>;
  for (int j0 = 0; j0 < columns; j0 += kPanelColumns) {
    const int nj = std::min(kPanelColumns, columns - j0);
    // A missing column reads the last one again; its sums are not used.
    const double* p[kPanelColumns];
    for (int jj = 0; jj < kPanelColumns; ++jj) {
      p[jj] = panel + static_cast<std::ptrdiff_t>(first + j0 + std::min(jj, nj - 1)) * ld;
    }
    const int row_end = first + j0 + nj;  // rows i ≤ first + j for some j of the group
    for (int i0 = 0; i0 < row_end; i0 += kRows) {
      Pack sum[2][kPanelColumns];
      for (int jj = 0; jj < kPanelColumns; ++jj) {
        Splat(&sum[0][jj], 0.0);
        Splat(&sum[1][jj], 0.0);
      }
      const double* group = packed + static_cast<std::ptrdiff_t>(i0 / kRows) * depth * kRows;
      for (int k = 0; k < depth; ++k) {
        Pack low;
        Pack high;
        LoadGroupRow(&low, &high, group + k * kRows);
        for (int jj = 0; jj < kPanelColumns; ++jj) {
          Pack pk;
          Splat(&pk, p[jj][k]);
          sum[0][jj] += low * pk;
          sum[1][jj] += high * pk;
        }
      }
      if (nj == kPanelColumns && i0 + kRows - 1 <= first + j0) {  // wholly in the upper part
        for (int jj = 0; jj < kPanelColumns; ++jj) {
          double* column = c + static_cast<std::ptrdiff_t>(j0 + jj) * ldc + i0;
          Pack target;
          Load(&target, column);
          target -= sum[0][jj];
          Store(column, target);
          Load(&target, column + kW);
          target -= sum[1][jj];
          Store(column + kW, target);
        }
        continue;
      }
      for (int jj = 0; jj < nj; ++jj) {
        double sums[kRows];
        Store(sums, sum[0][jj]);
        Store(sums + kW, sum[1][jj]);
        double* column = c + static_cast<std::ptrdiff_t>(j0 + jj) * ldc;
        for (int l = 0; l < kRows && i0 + l <= first + j0 + jj; ++l) column[i0 + l] -= sums[l];
      }
    }
  }
}

// --- The entry points -------------------------------------------------------------------------

void AddTransposedProductPortable(const double* a, int ca, const double* b, int cb, int rows,
                                  double* target, int stride) {
  AddTransposedProductAny<Pack2>(a, ca, b, cb, rows, target, stride);
}
void SubtractProductPortable(const double* y, int na, const double* w, int nb, int t,
                             double* target, int stride) {
  SubtractProductAny<Pack2>(y, na, w, nb, t, target, stride);
}
void ProductPortable(const double* w, int na, const double* m, int t, double* y) {
  ProductAny<Pack2>(w, na, m, t, y);
}
void SubtractPanelProductPortable(const double* packed, const double* panel, int ld, int depth,
                                  int first, int columns, double* c, int ldc) {
  SubtractPanelProductAny<Pack2>(packed, panel, ld, depth, first, columns, c, ldc);
}
void PackPanelPortable(const double* panel, int ld, int depth, int columns, int group_begin,
                       int group_end, double* packed) {
  PackPanelAny<Pack2>(panel, ld, depth, columns, group_begin, group_end, packed);
}
void SolvePanelPortable(const double* u, int ldu, double* panel, int ld, int depth, int columns,
                        int group_begin, int group_end, double* packed) {
  SolvePanelAny<Pack2>(u, ldu, panel, ld, depth, columns, group_begin, group_end, packed);
}

#if defined(__x86_64__)
// AVX2 without FMA (a separate feature, left off): a fused multiply-add rounds once where the
// portable kernels round twice, and the kernels must agree to the bit.
#define RTCAL_AVX2 __attribute__((target("avx2")))
RTCAL_AVX2 void AddTransposedProductAvx2(const double* a, int ca, const double* b, int cb, int rows,
                                         double* target, int stride) {
  AddTransposedProductAny<Pack4>(a, ca, b, cb, rows, target, stride);
}
RTCAL_AVX2 void SubtractProductAvx2(const double* y, int na, const double* w, int nb, int t,
                                    double* target, int stride) {
  SubtractProductAny<Pack4>(y, na, w, nb, t, target, stride);
}
RTCAL_AVX2 void ProductAvx2(const double* w, int na, const double* m, int t, double* y) {
  ProductAny<Pack4>(w, na, m, t, y);
}
RTCAL_AVX2 void SubtractPanelProductAvx2(const double* packed, const double* panel, int ld,
                                         int depth, int first, int columns, double* c, int ldc) {
  SubtractPanelProductAny<Pack4>(packed, panel, ld, depth, first, columns, c, ldc);
}
RTCAL_AVX2 void PackPanelAvx2(const double* panel, int ld, int depth, int columns, int group_begin,
                              int group_end, double* packed) {
  PackPanelAny<Pack4>(panel, ld, depth, columns, group_begin, group_end, packed);
}
RTCAL_AVX2 void SolvePanelAvx2(const double* u, int ldu, double* panel, int ld, int depth,
                               int columns, int group_begin, int group_end, double* packed) {
  SolvePanelAny<Pack4>(u, ldu, panel, ld, depth, columns, group_begin, group_end, packed);
}
#undef RTCAL_AVX2
#endif

#undef RTCAL_KERNEL

}  // namespace

const BlockKernels& PortableKernels() {
  static const BlockKernels kernels{AddTransposedProductPortable,
                                    SubtractProductPortable,
                                    ProductPortable,
                                    SubtractPanelProductPortable,
                                    PackPanelPortable,
                                    SolvePanelPortable,
                                    kGroup<Pack2>,
                                    "packs of 2"};
  return kernels;
}

const BlockKernels* Avx2Kernels() {
#if defined(__x86_64__)
  // libgcc's test includes the operating system's support (XGETBV) for the AVX registers.
  static const bool available = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  static const BlockKernels kernels{AddTransposedProductAvx2,
                                    SubtractProductAvx2,
                                    ProductAvx2,
                                    SubtractPanelProductAvx2,
                                    PackPanelAvx2,
                                    SolvePanelAvx2,
                                    kGroup<Pack4>,
                                    "AVX2"};
  return available ? &kernels : nullptr;
#else
  return nullptr;
#endif
}

const BlockKernels& Kernels() {
  static const BlockKernels& chosen = Avx2Kernels() != nullptr ? *Avx2Kernels() : PortableKernels();
  return chosen;
}

}  // namespace rtcal::adjust::internal
