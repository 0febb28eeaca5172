// The normal equations' block kernels and the Cholesky factorisation's panel solve and product against plain
// loops: the same results to the last bit, for the compiled sizes and the general ones, on the portable kernels and (where the processor has
// AVX2) the AVX2 ones, leaving every element outside the target block as it was.

#include "adjust/block_kernels.h"

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rtcal::adjust::internal {
namespace {

std::vector<const BlockKernels*> Implementations() {
  std::vector<const BlockKernels*> all{&PortableKernels()};
  if (Avx2Kernels() != nullptr) all.push_back(Avx2Kernels());
  return all;
}

std::vector<double> Random(std::size_t n, std::mt19937* random) {
  std::uniform_real_distribution<double> value(-2.0, 2.0);
  std::vector<double> v(n);
  for (double& x : v) x = value(*random);
  return v;
}

// Bitwise equality, so that −0 and +0 or two NaNs are not confused.
bool SameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// The sizes compiled (3, 6, 9) and others, around the pack widths.
const int kSizes[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 13, 16};

// A target column-major with a stride larger than the block and an offset into it, so that
// writes outside the block show.
struct Target {
  int rows;
  int cols;
  int stride;
  int offset;
  std::vector<double> values;
  double* block() { return values.data() + offset; }
};

Target MakeTarget(int rows, int cols, std::mt19937* random) {
  const int stride = rows + 3;
  const int offset = 2 + stride;
  return {rows, cols, stride, offset,
          Random(static_cast<std::size_t>(offset + stride * (cols + 1)), random)};
}

TEST(BlockKernels, AddTransposedProductEqualsThePlainLoopToTheBit) {
  std::mt19937 random(11);
  for (const BlockKernels* kernels : Implementations()) {
    for (const int ca : kSizes) {
      for (const int cb : kSizes) {
        for (const int rows : {1, 2, 3}) {
          SCOPED_TRACE(std::string(kernels->name) + ": " + std::to_string(ca) + " × " +
                       std::to_string(cb) + ", " + std::to_string(rows) + " rows");
          const std::vector<double> a = Random(static_cast<std::size_t>(rows * ca), &random);
          const std::vector<double> b = Random(static_cast<std::size_t>(rows * cb), &random);
          Target computed = MakeTarget(ca, cb, &random);
          Target expected = computed;
          for (int r = 0; r < rows; ++r) {
            for (int j = 0; j < cb; ++j) {
              for (int i = 0; i < ca; ++i) {
                expected.block()[i + j * expected.stride] += a[r * ca + i] * b[r * cb + j];
              }
            }
          }
          kernels->add_transposed_product(a.data(), ca, b.data(), cb, rows, computed.block(),
                                          computed.stride);
          EXPECT_TRUE(SameBits(computed.values, expected.values));
        }
      }
    }
  }
}

TEST(BlockKernels, SubtractProductEqualsThePlainLoopToTheBit) {
  std::mt19937 random(12);
  for (const BlockKernels* kernels : Implementations()) {
    for (const int na : kSizes) {
      for (const int nb : kSizes) {
        for (const int t : {1, 2, 3}) {
          SCOPED_TRACE(std::string(kernels->name) + ": " + std::to_string(na) + " × " +
                       std::to_string(nb) + ", t = " + std::to_string(t));
          const std::vector<double> y = Random(static_cast<std::size_t>(na * t), &random);
          const std::vector<double> w = Random(static_cast<std::size_t>(nb * t), &random);
          Target computed = MakeTarget(na, nb, &random);
          Target expected = computed;
          for (int j = 0; j < nb; ++j) {
            for (int k = 0; k < t; ++k) {
              for (int i = 0; i < na; ++i) {
                expected.block()[i + j * expected.stride] -= y[k * na + i] * w[k * nb + j];
              }
            }
          }
          kernels->subtract_product(y.data(), na, w.data(), nb, t, computed.block(),
                                    computed.stride);
          EXPECT_TRUE(SameBits(computed.values, expected.values));
        }
      }
    }
  }
}

TEST(BlockKernels, ProductEqualsThePlainLoopToTheBit) {
  std::mt19937 random(13);
  for (const BlockKernels* kernels : Implementations()) {
    for (const int na : kSizes) {
      for (const int t : {1, 2, 3}) {
        SCOPED_TRACE(std::string(kernels->name) + ": " + std::to_string(na) +
                     " rows, t = " + std::to_string(t));
        const std::vector<double> w = Random(static_cast<std::size_t>(na * t), &random);
        const std::vector<double> m = Random(static_cast<std::size_t>(t * t), &random);
        // One element past y shows a write beyond it.
        std::vector<double> computed = Random(static_cast<std::size_t>(na * t + 1), &random);
        std::vector<double> expected = computed;
        for (int k = 0; k < t; ++k) {
          for (int i = 0; i < na; ++i) {
            double sum = 0.0;
            for (int l = 0; l < t; ++l) sum += w[l * na + i] * m[k * t + l];
            expected[k * na + i] = sum;
          }
        }
        kernels->product(w.data(), na, m.data(), t, computed.data());
        EXPECT_TRUE(SameBits(computed, expected));
      }
    }
  }
}

// The trailing update of a blocked Cholesky factorisation over one tile: each sum from 0 in k's
// order, then subtracted, on the upper triangle only; a tile of the first columns (first = 0) and
// tiles further right, of widths around the register tile's.
TEST(BlockKernels, PanelProductEqualsThePlainLoopOnTheUpperTriangleToTheBit) {
  std::mt19937 random(14);
  for (const BlockKernels* kernels : Implementations()) {
    for (const int depth : {1, 5, 64}) {
      for (const int first : {0, 3, 16, 37}) {
        for (const int columns : {1, 3, 4, 7, 8, 13, 64}) {
          SCOPED_TRACE(std::string(kernels->name) + ": depth " + std::to_string(depth) +
                       ", columns " + std::to_string(first) + " + " + std::to_string(columns));
          const int panel_columns = first + columns;
          const int ld = depth + 2;
          const std::vector<double> panel =
              Random(static_cast<std::size_t>(ld * panel_columns), &random);
          std::vector<double> packed(kernels->PackedPanelSize(depth, panel_columns));
          kernels->pack_panel(panel.data(), ld, depth, panel_columns, 0,
                              kernels->PanelGroups(panel_columns), packed.data());
          Target computed = MakeTarget(panel_columns, columns, &random);
          Target expected = computed;
          for (int j = 0; j < columns; ++j) {
            for (int i = 0; i <= first + j; ++i) {
              double sum = 0.0;
              for (int k = 0; k < depth; ++k) {
                sum += panel[static_cast<std::size_t>(i * ld + k)] *
                       panel[static_cast<std::size_t>((first + j) * ld + k)];
              }
              expected.block()[i + j * expected.stride] -= sum;
            }
          }
          kernels->subtract_panel_product(packed.data(), panel.data(), ld, depth, first, columns,
                                          computed.block(), computed.stride);
          EXPECT_TRUE(SameBits(computed.values, expected.values));
        }
      }
    }
  }
}

// The panel solve of the factorisation: Uᵀ X = B by forward substitution over a range of column
// groups, each row's sum in order and then divided, to the bit; the columns of other groups and
// the rows below the panel left as they were, the packs as pack_panel gives of X.
TEST(BlockKernels, PanelSolveEqualsTheForwardSubstitutionToTheBit) {
  std::mt19937 random(15);
  for (const BlockKernels* kernels : Implementations()) {
    for (const int depth : {1, 5, 64}) {
      for (const int columns : {1, 3, 8, 13, 64}) {
        SCOPED_TRACE(std::string(kernels->name) + ": depth " + std::to_string(depth) +
                     ", columns " + std::to_string(columns));
        const int ld = depth + 2;
        // U upper triangular with a dominant diagonal (a factor's shape), leading dimension ld.
        std::vector<double> u = Random(static_cast<std::size_t>(ld * depth), &random);
        for (int r = 0; r < depth; ++r) u[static_cast<std::size_t>(r * ld + r)] = 3.0 + r;
        const std::vector<double> b = Random(static_cast<std::size_t>(ld * columns), &random);
        const int groups = kernels->PanelGroups(columns);
        const int group_begin = groups > 1 ? 1 : 0;
        std::vector<double> expected = b;
        for (int g = group_begin; g < groups; ++g) {
          for (int j = g * kernels->panel_group;
               j < std::min(columns, (g + 1) * kernels->panel_group); ++j) {
            double* x = expected.data() + j * ld;
            for (int r = 0; r < depth; ++r) {
              double value = x[r];
              for (int i = 0; i < r; ++i) value -= u[static_cast<std::size_t>(r * ld + i)] * x[i];
              x[r] = value / u[static_cast<std::size_t>(r * ld + r)];
            }
          }
        }
        std::vector<double> computed = b;
        std::vector<double> packed(kernels->PackedPanelSize(depth, columns), -1.0);
        kernels->solve_panel(u.data(), ld, computed.data(), ld, depth, columns, group_begin, groups,
                             packed.data());
        EXPECT_TRUE(SameBits(computed, expected));
        std::vector<double> repacked(packed.size(), -1.0);
        kernels->pack_panel(expected.data(), ld, depth, columns, group_begin, groups,
                            repacked.data());
        EXPECT_TRUE(SameBits(packed, repacked));
      }
    }
  }
}

TEST(BlockKernels, TheChosenKernelsAreAvx2WhereTheProcessorHasIt) {
  const BlockKernels* avx2 = Avx2Kernels();
  EXPECT_EQ(&Kernels(), avx2 != nullptr ? avx2 : &PortableKernels());
  RecordProperty("kernels", Kernels().name);
}

}  // namespace
}  // namespace rtcal::adjust::internal
