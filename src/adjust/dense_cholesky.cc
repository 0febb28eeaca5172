#include "adjust/dense_cholesky.h"

#include <algorithm>
#include <vector>

#include <Eigen/Cholesky>

#include "rtcal/core/parallel.h"

namespace rtcal::adjust::internal {
namespace {

// Columns per block and tile: wide enough for Eigen's products to run near their peak, narrow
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
  for (int k = 0; k < blocks; ++k) {
    const int s = start(k);
    const int kw = width(k);
    Eigen::Ref<Eigen::MatrixXd> diagonal = a.block(s, s, kw, kw);
    const Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>, Eigen::Upper> llt(diagonal);
    if (llt.info() != Eigen::Success) return false;
    if (k + 1 == blocks) break;
    // The panel (block row k right of the diagonal): U_kkᵀ⁻¹ A_kj.
    ForTiles(
        k + 1, blocks, threads, [&](int j) { return static_cast<double>(width(j)); },
        [&](int j) {
          auto tile = a.block(s, start(j), kw, width(j));
          diagonal.triangularView<Eigen::Upper>().transpose().solveInPlace(tile);
        });
    // The trailing matrix's upper triangle: A_ij −= U_kiᵀ U_kj for k < i ≤ j, tile j being the
    // rows above its diagonal block (one product) and its diagonal block (a rank update).
    const int trailing = start(k + 1);
    ForTiles(
        k + 1, blocks, threads,
        [&](int j) {
          return static_cast<double>(width(j)) * (start(j) - trailing + 0.5 * width(j));
        },
        [&](int j) {
          const int c = start(j);
          const int w = width(j);
          if (c > trailing) {
            a.block(trailing, c, c - trailing, w).noalias() -=
                a.block(s, trailing, kw, c - trailing).transpose() * a.block(s, c, kw, w);
          }
          a.block(c, c, w, w)
              .selfadjointView<Eigen::Upper>()
              .rankUpdate(a.block(s, c, kw, w).transpose(), -1.0);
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
