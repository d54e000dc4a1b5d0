// TaskPair: both pieces run, on two threads when asked, and errors reach the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>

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
