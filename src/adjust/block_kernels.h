#pragma once
// The small dense products the normal equations are made of, in SIMD registers.
//
// Every observation adds JᵀJ products of its Jacobian blocks (2 × 9 and 2 × 3 for a BAL camera
// and point) to the normal equations, and every eliminated point subtracts W V⁻¹ Wᵀ from the
// reduced system block pair by block pair (9 × 3 times 3 × 9): tens of thousands of tiny
// products per iteration. Eigen's products are built for larger matrices (their dispatch costs
// more than a 9 × 9 block's arithmetic), and GCC leaves the plain loops scalar: a column of 9 is
// not a whole number of pairs. The blocked Cholesky factorisation of the reduced system has its
// trailing update here too: Eigen's products run at the build's SSE2 width. These kernels hold each target column in registers, in packs of 2
// (SSE2, NEON: every 64-bit target) or, where the processor has AVX2, of 4, and subtract or add
// the terms into it in the plain loop's order, without fused multiply-adds: their results equal
// the plain loops' to the last bit, on every processor.
//
// Blocks are column-major with a leading dimension ("stride"); the compiled sizes are those of
// poses (6), BAL cameras (9) and points (3), any other size takes a general loop.

#include <cstddef>

namespace rtcal::adjust::internal {

/// One implementation of the kernels.
struct BlockKernels {
  /// target(i, j) += Σ_r a(r, i) b(r, j) for row-major a (rows × ca) and b (rows × cb): the
  /// product of an observation's Jacobian blocks.
  void (*add_transposed_product)(const double* a, int ca, const double* b, int cb, int rows,
                                 double* target, int stride);
  /// target(i, j) −= Σ_k y(i, k) w(j, k) for column-major y (na × t) and w (nb × t): one block
  /// pair's W V⁻¹ Wᵀ, with y = W V⁻¹.
  void (*subtract_product)(const double* y, int na, const double* w, int nb, int t, double* target,
                           int stride);
  /// y(i, k) = Σ_l w(i, l) m(l, k) for column-major w (na × t) and m (t × t), y column-major
  /// na × t (its stride na): a W block times its point's V⁻¹.
  void (*product)(const double* w, int na, const double* m, int t, double* y);
  /// The trailing update of a blocked Cholesky factorisation over one tile's upper triangle:
  /// c(i, j) −= Σ_k p(k, i) p(k, first + j) for j < columns and i ≤ first + j, with the panel
  /// p (depth × first + columns) column-major with leading dimension ld, c column-major with
  /// leading dimension ldc. `packed` holds the panel's columns as `pack_panel` wrote them. Each
  /// element's sum runs over k in order from 0 and is then subtracted, on every implementation.
  void (*subtract_panel_product)(const double* packed, const double* panel, int ld, int depth,
                                 int first, int columns, double* c, int ldc);
  /// Packs the panel's column groups [group_begin, group_end) of `panel_group` columns each (of
  /// `columns` in all; the last group padded with zeros) for `subtract_panel_product`: group g
  /// takes depth × panel_group doubles from packed + g · depth · panel_group.
  void (*pack_panel)(const double* panel, int ld, int depth, int columns, int group_begin,
                     int group_end, double* packed);
  /// The panel solve of a blocked Cholesky factorisation for the column groups [group_begin,
  /// group_end): packs them as `pack_panel` does, solves Uᵀ X = B in the packs, B being the
  /// panel (depth × columns, column-major, leading dimension ld) and U the diagonal block's
  /// upper triangular factor (depth × depth, leading dimension ldu), and writes X over B, leaving
  /// `packed` as `pack_panel` would of X. Forward substitution, each row's sum in order and then
  /// divided by U's diagonal, on every implementation.
  void (*solve_panel)(const double* u, int ldu, double* panel, int ld, int depth, int columns,
                      int group_begin, int group_end, double* packed);
  /// Columns per packed group of the panel.
  int panel_group;
  /// The packed groups of a panel of `columns` columns, and the doubles they take at `depth`.
  int PanelGroups(int columns) const { return (columns + panel_group - 1) / panel_group; }
  std::size_t PackedPanelSize(int depth, int columns) const {
    return static_cast<std::size_t>(PanelGroups(columns)) * static_cast<std::size_t>(depth) *
           static_cast<std::size_t>(panel_group);
  }
  /// What the implementation runs on, for benchmarks and tests ("packs of 2", "AVX2").
  const char* name;
};

/// The kernels for this processor, chosen once: AVX2 where the processor has it and the build
/// targets x86-64, else the portable ones.
const BlockKernels& Kernels();

/// The portable kernels: packs of 2, which every 64-bit target's compiler maps to its SIMD
/// registers (or to scalars where it has none).
const BlockKernels& PortableKernels();

/// The AVX2 kernels, or null where the processor lacks AVX2 or the build is not for x86-64.
const BlockKernels* Avx2Kernels();

}  // namespace rtcal::adjust::internal
