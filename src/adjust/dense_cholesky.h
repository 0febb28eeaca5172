#pragma once
// The Cholesky factorisation of the reduced camera system, and solves with it, on several
// threads.
//
// Eigen's LLT runs on one thread. The reduced system of a network of a few hundred images is
// factored at every iteration, and with the points eliminated in parallel that factorisation
// became the largest serial part of an iteration (a quarter of a 49-image BAL problem's time at
// 2 threads). This is a right-looking blocked factorisation whose panel solves and trailing
// updates run on the threads in column groups and tiles: Eigen's LLT of the diagonal blocks, and
// the panel solve and the trailing update (most of the arithmetic) from block_kernels.h, in AVX2
// where the processor has it. The tiles are fixed by the matrix size
// alone, so that the factor is the same to the last bit on any number of threads, and the
// kernels agree to the bit, so that it is the same on any x86-64 processor too.

#include <Eigen/Core>

namespace rtcal::adjust::internal {

/// Factors the symmetric positive definite `a` in place as a = UᵀU, reading and overwriting its
/// upper triangle only (the strictly lower triangle is left as it was). False when `a` is not
/// numerically positive definite (the test of Eigen's LLT).
bool FactorUpper(Eigen::Ref<Eigen::MatrixXd> a, int threads);

/// Solves UᵀU x = b in place for U from `FactorUpper`; the columns of b are split over the
/// threads.
void SolveWithUpperFactor(const Eigen::Ref<const Eigen::MatrixXd>& factor,
                          Eigen::Ref<Eigen::MatrixXd> b, int threads);

}  // namespace rtcal::adjust::internal
