#include "adjust/dense_cholesky.h"

#include <algorithm>
#include <vector>

#include <Eigen/Cholesky>

#include "rtcal/core/parallel.h"

#include "adjust/block_kernels.h"

namespace rtcal::adjust::internal {
namespace {

// Columns per block and tile: deep enough for the panel products to run near their peak, narrow
// enough that the trailing update of a few hundred columns has tiles for two threads.
constexpr int kBlock = 64;

// Splits tiles [first, last) over `threads` contiguous runs of about equal weight(tile) and
// runs work(tile) for each, every run on its own thread.
template <typename Weight, typename Work>
void ForTiles(int first, int last, int threads, const Weight& weight, const Work& work) {
  if (last <= first) return;
  std::vector<double> cumulative(static_cast<std::size_t>(last - first) + 1, 0.0);
  for (int j = first; j < last; ++j) {
    cumulative[static_cast<std::size_t>(j - first) + 1] =
        cumulative[static_cast<std::size_t>(j - first)] + weight(j);
  }
  ParallelForWeighted(threads, cumulative, [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t j = begin; j < end; ++j) work(first + static_cast<int>(j));
  });
}

}  // namespace

bool FactorUpper(Eigen::Ref<Eigen::MatrixXd> a, int threads) {
  const int n = static_cast<int>(a.rows());
  const int blocks = (n + kBlock - 1) / kBlock;
  const auto start = [](int block) { return block * kBlock; };
  const auto width = [&](int block) { return std::min(kBlock, n - block * kBlock); };
  const int ld = static_cast<int>(a.outerStride());
  const BlockKernels& kernels = Kernels();
  // Kept from call to call on each thread: a fresh buffer would fault its pages in again. (The
  // ranges below run on other threads, whose own copies are not this one: they take its data.)
  thread_local std::vector<double> packed_panel;
  for (int k = 0; k < blocks; ++k) {
    const int s = start(k);
    const int kw = width(k);
    Eigen::Ref<Eigen::MatrixXd> diagonal = a.block(s, s, kw, kw);
    const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Upper> llt(diagonal);
    if (llt.info() != Eigen::Success) return false;
    if (k + 1 == blocks) break;
    // The panel (block row k right of the diagonal): U_kkᵀ⁻¹ A_kj, solved in the packed groups
    // the trailing update reads (Eigen's triangular solve ran at SSE2 width, at a fifth of the
    // instructions' rate of the update), and written back.
    const int trailing = start(k + 1);
    const int columns = n - trailing;
    const int groups = kernels.PanelGroups(columns);
    double* const panel = &a(s, trailing);
    const std::size_t packed_size = kernels.PackedPanelSize(kw, columns);
    if (packed_panel.size() < packed_size) packed_panel.resize(packed_size);
    double* const packed = packed_panel.data();
    ParallelFor(threads, static_cast<std::size_t>(groups),
                [&](int, std::size_t begin, std::size_t end) {
                  kernels.solve_panel(diagonal.data(), ld, panel, ld, kw, columns,
                                      static_cast<int>(begin), static_cast<int>(end), packed);
                });
    // The trailing matrix's upper triangle: A_ij −= U_kiᵀ U_kj for k < i ≤ j, tile j being the
    // rows above its diagonal block and its diagonal block's upper triangle.
    ForTiles(
        k + 1, blocks, threads,
        [&](int j) {
          return static_cast<double>(width(j)) * (start(j) - trailing + 0.5 * width(j));
        },
        [&](int j) {
          kernels.subtract_panel_product(packed, panel, ld, kw, start(j) - trailing, width(j),
                                         &a(trailing, start(j)), ld);
        });
  }
  return true;
}

void SolveWithUpperFactor(const Eigen::Ref<const Eigen::MatrixXd>& factor,
                          Eigen::Ref<Eigen::MatrixXd> b, int threads) {
  const auto u = factor.triangularView<Eigen::Upper>();
  ParallelFor(
      threads, static_cast<std::size_t>(b.cols()), [&](int, std::size_t begin, std::size_t end) {
        auto columns =
            b.middleCols(static_cast<Eigen::Index>(begin), static_cast<Eigen::Index>(end - begin));
        u.transpose().solveInPlace(columns);
        u.solveInPlace(columns);
      });
}

}  // namespace rtcal::adjust::internal
