// The strided pack of our float kernels (sgemm::packStrided): a transpose into panels of
// W lanes, lanes past the count zero. Exact, for the panel widths of both kernels (AVX2:
// 6 and 16, AVX-512: 12 and 32), whichever of them this machine runs, over lane counts and
// depths on each side of its 4 x 4 blocks.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "cemrl/nn/sgemm_blocking.h"

namespace cemrl::nn {
namespace {

template <Index W>
void checkTranspose() {
  std::mt19937 rng(static_cast<unsigned>(W));
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (Index lanes = 1; lanes <= W; ++lanes) {
    for (Index kc : {1, 2, 3, 4, 5, 7, 8, 255, 256}) {
      const Index ld = kc + 3;  // lanes strided, with a gap between them
      std::vector<float> src(static_cast<std::size_t>(ld * lanes));
      for (float& v : src) v = u(rng);
      // One float past the panel: nothing may land there.
      std::vector<float> panel(static_cast<std::size_t>(kc * W + 1), 7.0f);
      sgemm::packStrided<W>(src.data(), ld, lanes, kc, panel.data());
      for (Index p = 0; p < kc; ++p)
        for (Index i = 0; i < W; ++i) {
          const float expected = i < lanes ? src[static_cast<std::size_t>(p + i * ld)] : 0.0f;
          ASSERT_EQ(panel[static_cast<std::size_t>(p * W + i)], expected)
              << "W " << W << ", " << lanes << " lanes, depth " << kc << ": lane " << i
              << " at depth " << p;
        }
      ASSERT_EQ(panel.back(), 7.0f) << "wrote past the panel: W " << W << ", depth " << kc;
    }
  }
}

TEST(SgemmPack, StridedLanesAreTransposedExactly) {
  checkTranspose<6>();
  checkTranspose<16>();
  checkTranspose<12>();
  checkTranspose<32>();
}

}  // namespace
}  // namespace cemrl::nn
