// TaskPair: both pieces run, on two threads when asked, and errors reach the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <random>
#include <stdexcept>
#include <thread>

#include "cemrl/nn/gemm.h"
#include "cemrl/nn/gemm_bf16.h"
#include "cemrl/nn/task_pair.h"

using cemrl::nn::TaskPair;

TEST(TaskPair, RunsBothPiecesOnTheCallerWithOneThread) {
  TaskPair pair(1);
  EXPECT_EQ(pair.threads(), 1);
  std::thread::id first, second;
  pair.run([&] { first = std::this_thread::get_id(); },
           [&] { second = std::this_thread::get_id(); });
  EXPECT_EQ(first, std::this_thread::get_id());
  EXPECT_EQ(second, std::this_thread::get_id());
}

TEST(TaskPair, RunsTheSecondPieceOnItsWorkerWithTwoThreads) {
  TaskPair pair(2);
  EXPECT_EQ(pair.threads(), 2);
  std::thread::id worker;
  for (int i = 0; i < 1000; ++i) {
    int a = 0, b = 0;
    std::thread::id first, second;
    pair.run(
        [&] {
          first = std::this_thread::get_id();
          a = i;
        },
        [&] {
          second = std::this_thread::get_id();
          b = 2 * i;
        });
    // run() returns only after both: their writes are visible here.
    ASSERT_EQ(a, i);
    ASSERT_EQ(b, 2 * i);
    ASSERT_EQ(first, std::this_thread::get_id());
    ASSERT_NE(second, std::this_thread::get_id());
    if (i == 0) worker = second;
    ASSERT_EQ(second, worker) << "one persistent worker";
  }
}

TEST(TaskPair, PiecesOverlapInTime) {
  // Each piece waits for the other to start: finishes only if they run at once.
  TaskPair pair(2);
  std::atomic<int> started{0};
  auto piece = [&] {
    started.fetch_add(1);
    while (started.load() < 2) std::this_thread::yield();
  };
  pair.run(piece, piece);
  EXPECT_EQ(started.load(), 2);
}

TEST(TaskPair, ErrorsOfEitherPieceReachTheCallerAfterBothFinished) {
  for (int threads : {1, 2}) {
    TaskPair pair(threads);
    bool other_ran = false;
    EXPECT_THROW(pair.run([] { throw std::runtime_error("first"); }, [&] { other_ran = true; }),
                 std::runtime_error);
    EXPECT_TRUE(other_ran);
    other_ran = false;
    try {
      pair.run([&] { other_ran = true; }, [] { throw std::logic_error("second"); });
      ADD_FAILURE() << "no exception";
    } catch (const std::logic_error& e) {
      EXPECT_STREQ(e.what(), "second");
    }
    EXPECT_TRUE(other_ran);
    // Still usable afterwards.
    int n = 0;
    pair.run([&] { ++n; }, [&] { ++n; });
    EXPECT_EQ(n, 2);
  }
}

TEST(TaskPair, RejectsOtherThreadCounts) {
  EXPECT_THROW(TaskPair(0), std::invalid_argument);
  EXPECT_THROW(TaskPair(3), std::invalid_argument);
}

namespace {
using cemrl::nn::Matrix;
using cemrl::nn::Precision;

Matrix<float> randomMatrix(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<float> normal;
  Matrix<float> m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

bool sameBits(const Matrix<float>& x, const Matrix<float>& y) {
  return x.rows() == y.rows() && x.cols() == y.cols() &&
         std::memcmp(x.data(), y.data(), sizeof(float) * x.size()) == 0;
}
}  // namespace

// The worker's precision flag is its own thread's: run() must hand it the caller's, or
// a bf16 update would compute the worker's half (a critic, a column half) in fp32.
TEST(TaskPair, TheWorkerRunsUnderTheCallersGemmPrecision) {
  std::mt19937_64 rng(46);
  // A shape our kernels take at fp32 and one Eigen takes (a single column).
  for (const int n : {64, 1}) {
    const Matrix<float> a = randomMatrix(48, 40, rng), b = randomMatrix(40, n, rng);
    Matrix<float> fp32(48, n), bf16(48, n);
    cemrl::nn::gemm<float>(fp32, a, false, b, false, false);
    cemrl::nn::gemmBf16(48, n, 40, a.data(), a.outerStride(), false, b.data(), b.outerStride(),
                        false, bf16.data(), bf16.outerStride(), false);
    ASSERT_FALSE(sameBits(fp32, bf16)) << "inputs that cannot tell the two apart";

    TaskPair pair(2);
    // Bf16, then Fp32 again, then Bf16: the worker follows each run's caller, it does not
    // keep the flag of an earlier run.
    for (const Precision precision : {Precision::Bf16, Precision::Fp32, Precision::Bf16}) {
      cemrl::nn::ScopedGemmPrecision scope(precision);
      Matrix<float> mine(48, n), theirs(48, n);
      Precision seen = precision == Precision::Bf16 ? Precision::Fp32 : Precision::Bf16;
      pair.run([&] { cemrl::nn::gemm<float>(mine, a, false, b, false, false); },
               [&] {
                 seen = cemrl::nn::gemmPrecision();
                 cemrl::nn::gemm<float>(theirs, a, false, b, false, false);
               });
      const Matrix<float>& expected = precision == Precision::Bf16 ? bf16 : fp32;
      EXPECT_EQ(seen, precision);
      EXPECT_TRUE(sameBits(theirs, expected)) << "worker, n = " << n;
      EXPECT_TRUE(sameBits(mine, expected)) << "caller, n = " << n;
    }
  }
  // The caller's own flag is left as it was.
  EXPECT_EQ(cemrl::nn::gemmPrecision(), Precision::Fp32);
}
