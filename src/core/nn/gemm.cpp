#include "cemrl/nn/gemm.h"

#include <type_traits>

#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/nn/packing_scratch.h"
#include "cemrl/nn/sgemm_blocked.h"
#include "cemrl/nn/shape_check.h"

namespace cemrl::nn {
namespace {

// Eigen's blocking sizes (the same heuristic its own products use) over our buffers.
template <typename Scalar>
class ScratchBlocking : public Eigen::internal::level3_blocking<Scalar, Scalar> {
 public:
  ScratchBlocking(Index m, Index n, Index k) {
    this->m_mc = m;
    this->m_nc = n;
    this->m_kc = k;
    Eigen::internal::computeProductBlockingSizes<Scalar, Scalar, 1>(this->m_kc, this->m_mc,
                                                                   this->m_nc, Index(1));
    this->m_blockA = packingScratch<Scalar>(0, this->m_mc * this->m_kc);
    this->m_blockB = packingScratch<Scalar>(1, this->m_kc * this->m_nc);
  }
};

template <typename Scalar, int OrderA, int OrderB>
void kernel(Matrix<Scalar>& c, const ConstRef<Scalar>& a, const ConstRef<Scalar>& b, Index k) {
  ScratchBlocking<Scalar> blocking(c.rows(), c.cols(), k);
  Eigen::internal::general_matrix_matrix_product<Index, Scalar, OrderA, false, Scalar, OrderB,
                                                 false, Eigen::ColMajor, 1>::
      run(c.rows(), c.cols(), k, a.data(), a.outerStride(), b.data(), b.outerStride(), c.data(),
          1, c.outerStride(), Scalar(1), blocking);
}

// Eigen's own choice of the coefficient-wise or matrix-vector path (no heap use);
// 20 is EIGEN_GEMM_TO_COEFFBASED_THRESHOLD.
bool eigenDirect(Index m, Index n, Index k) { return m == 1 || n == 1 || m + n + k < 20 || k == 0; }

template <typename Scalar, typename A, typename B>
void eigenProduct(Matrix<Scalar>& c, const A& a, const B& b, bool accumulate) {
  if (accumulate) c.noalias() += a * b;
  else c.noalias() = a * b;
}

}  // namespace

template <typename Scalar>
void gemm(Matrix<Scalar>& c, const ConstRef<Scalar>& a, bool transpose_a,
          const ConstRef<Scalar>& b, bool transpose_b, bool accumulate) {
  const Index m = transpose_a ? a.cols() : a.rows();
  const Index k = transpose_a ? a.rows() : a.cols();
  const Index kb = transpose_b ? b.cols() : b.rows();
  const Index n = transpose_b ? b.rows() : b.cols();
  if (k != kb || c.rows() != m || c.cols() != n)
    throwShape("gemm", "cannot multiply " + shapeString(m, k) + " by " + shapeString(kb, n) +
                           " into " + shapeString(c.rows(), c.cols()));
  if constexpr (std::is_same_v<Scalar, float>) {
    // Every float product, small ones included, so that a network's arithmetic does not
    // change with the batch size.
    if (gemmPrecision() == Precision::Bf16) {
      gemmBf16(m, n, k, a.data(), a.outerStride(), transpose_a, b.data(), b.outerStride(),
               transpose_b, c.data(), c.outerStride(), accumulate);
      return;
    }
  }
  if (eigenDirect(m, n, k)) {
    if (!transpose_a && !transpose_b) eigenProduct(c, a, b, accumulate);
    else if (transpose_a && !transpose_b) eigenProduct(c, a.transpose(), b, accumulate);
    else if (!transpose_a) eigenProduct(c, a, b.transpose(), accumulate);
    else eigenProduct(c, a.transpose(), b.transpose(), accumulate);
    return;
  }
  if constexpr (std::is_same_v<Scalar, float>) {
    if (sgemmKernelPays(m, n, k, transpose_a, transpose_b)) {
      sgemmBlocked(m, n, k, a.data(), a.outerStride(), transpose_a, b.data(), b.outerStride(),
                   transpose_b, c.data(), c.outerStride(), accumulate);
      return;
    }
  }
  if (!accumulate) c.setZero();
  // A transposed column-major matrix is the same memory read as row-major.
  constexpr int kCol = Eigen::ColMajor, kRow = Eigen::RowMajor;
  if (!transpose_a && !transpose_b) kernel<Scalar, kCol, kCol>(c, a, b, k);
  else if (transpose_a && !transpose_b) kernel<Scalar, kRow, kCol>(c, a, b, k);
  else if (!transpose_a) kernel<Scalar, kCol, kRow>(c, a, b, k);
  else kernel<Scalar, kRow, kRow>(c, a, b, k);
}

template <typename Scalar>
bool gemmColumnsExact(Index m, Index k, Index reference_cols) {
  if constexpr (std::is_same_v<Scalar, float>) {
    // The bf16 kernel's columns never depend on the others (gemm_bf16.h): gemm is exact.
    if (gemmPrecision() == Precision::Bf16) return true;
    // gemm's routing for the reference shape (it sends one column to Eigen's gemv).
    return reference_cols > 0 && !eigenDirect(m, reference_cols, k) &&
           sgemmKernelPays(m, reference_cols, k, false, false);
  } else {
    return false;
  }
}

template <typename Scalar>
void gemmColumnsAsIn(Matrix<Scalar>& c, const ConstRef<Scalar>& a, const ConstRef<Scalar>& b,
                     Index reference_cols) {
  const Index m = a.rows(), k = a.cols(), n = b.cols();
  if constexpr (std::is_same_v<Scalar, float>) {
    if (gemmPrecision() == Precision::Bf16) {  // column-independent: gemm is exact
      gemm<Scalar>(c, a, false, b, false, false);
      return;
    }
    if (n > 0 && gemmColumnsExact<Scalar>(m, k, reference_cols)) {
      if (b.rows() != k || c.rows() != m || c.cols() != n)
        throwShape("gemmColumnsAsIn", "cannot multiply " + shapeString(m, k) + " by " +
                                          shapeString(b.rows(), n) + " into " +
                                          shapeString(c.rows(), c.cols()));
      sgemmBlocked(m, n, k, a.data(), a.outerStride(), false, b.data(), b.outerStride(), false,
                   c.data(), c.outerStride(), false);
      return;
    }
  }
  gemm<Scalar>(c, a, false, b, false, false);
}

template bool gemmColumnsExact<float>(Index, Index, Index);
template bool gemmColumnsExact<double>(Index, Index, Index);
template void gemmColumnsAsIn<float>(Matrix<float>&, const ConstRef<float>&,
                                     const ConstRef<float>&, Index);
template void gemmColumnsAsIn<double>(Matrix<double>&, const ConstRef<double>&,
                                      const ConstRef<double>&, Index);
template void gemm<float>(Matrix<float>&, const ConstRef<float>&, bool, const ConstRef<float>&,
                          bool, bool);
template void gemm<double>(Matrix<double>&, const ConstRef<double>&, bool,
                           const ConstRef<double>&, bool, bool);

}  // namespace cemrl::nn
