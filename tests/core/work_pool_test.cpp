#include "covsim/core/work_pool.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "covsim/core/team.hpp"
#include "covsim/core/unicycle.hpp"

namespace covsim {
namespace {

// Many short passes back to back, each with its own closure and counters: a worker that ran
// an item twice, skipped one, or ran a later pass's items with an earlier pass's closure
// leaves a count other than 1 somewhere.
TEST(WorkPool, RunsEveryItemExactlyOnceInEveryPass) {
  for (int threads = 1; threads <= 8; ++threads) {
    WorkPool pool(threads);
    ASSERT_EQ(pool.threads(), threads);
    std::vector<std::unique_ptr<std::vector<std::atomic<int>>>> passes;
    for (int pass = 0; pass < 300; ++pass) {
      const int n = pass % 7 == 0 ? pass % 3 : 1 + pass % 61;  // 0, 1 and 2 items too
      passes.push_back(std::make_unique<std::vector<std::atomic<int>>>(n));
      std::vector<std::atomic<int>>& count = *passes.back();
      pool.run(n, [&count](int i) { count[static_cast<std::size_t>(i)].fetch_add(1); });
      for (int i = 0; i < n; ++i)
        ASSERT_EQ(count[static_cast<std::size_t>(i)].load(), 1)
            << threads << " threads, pass " << pass << ", item " << i;
    }
    for (const auto& count : passes) {
      for (const std::atomic<int>& c : *count) ASSERT_EQ(c.load(), 1) << threads << " threads";
    }
  }
}

// The item that holds one thread must not hold the others' share: with a fixed split the
// stuck thread would own half the items, and the pass would never finish.
TEST(WorkPool, OtherThreadsTakeTheWorkOfAStuckOne) {
  for (int threads = 2; threads <= 4; ++threads) {
    WorkPool pool(threads);
    constexpr int kItems = 64;
    std::atomic<int> done{0};
    std::atomic<bool> gave_up{false};
    pool.run(kItems, [&](int i) {
      if (i == 0) {
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (done.load() < kItems - 1) {
          if (std::chrono::steady_clock::now() > deadline) {
            gave_up = true;
            break;
          }
          std::this_thread::sleep_for(std::chrono::microseconds(100));
        }
      }
      done.fetch_add(1);
    });
    EXPECT_FALSE(gave_up) << threads << " threads";
    EXPECT_EQ(done.load(), kItems);
  }
}

TEST(WorkPool, RethrowsAnItemsExceptionAndStaysUsable) {
  for (int threads = 1; threads <= 4; ++threads) {
    WorkPool pool(threads);
    // Every item throws, so the exception comes from a worker as often as from the caller.
    for (int pass = 0; pass < 20; ++pass) {
      try {
        pool.run(16, [](int i) { throw std::runtime_error("item " + std::to_string(i)); });
        FAIL() << "no exception, " << threads << " threads";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("item ", 0), 0u) << e.what();
      }
    }
    std::vector<std::atomic<int>> count(100);
    pool.run(100, [&](int i) { count[static_cast<std::size_t>(i)].fetch_add(1); });
    for (const std::atomic<int>& c : count) ASSERT_EQ(c.load(), 1) << threads << " threads";
  }
}

TEST(WorkPool, RejectsFewerThanOneThread) { EXPECT_THROW(WorkPool(0), std::invalid_argument); }

// The team's passes (per-agent footprints, and with the global law the global map's
// deposit) give the same bits for every thread count, step after step.
TEST(WorkPool, TeamStepsAreBitIdenticalForOneToEightThreads) {
  const Grid g = make_grid(Domain{0, 0, 25, 25}, 0.05);
  const std::vector<Obstacle> obstacles{Obstacle{{11, 15}, 1, 1}, Obstacle{{15, 5}, 1, 1}};
  const SensingParams sp{6.0, kPi / 6.0};
  const CoverageParams cp{0.7, 0.3, 1.0};
  const std::vector<Pose> start{
      {5, 5, 0.3}, {20, 5, 2.0}, {12, 12, -1.0}, {4, 20, -0.5}, {20, 20, 3.0}};
  for (const LawMap law : {LawMap::own, LawMap::global}) {
    std::vector<std::unique_ptr<CoverageTeam>> teams;
    std::vector<std::vector<Pose>> poses;
    for (int threads = 1; threads <= 8; ++threads) {
      teams.push_back(std::make_unique<CoverageTeam>(g, obstacles, start.size(), sp, cp, law));
      poses.push_back(start);
    }
    for (int step = 0; step < 40; ++step) {
      for (std::size_t t = 0; t < teams.size(); ++t) {
        teams[t]->step(poses[t], 0.5, static_cast<int>(t) + 1);
        for (std::size_t i = 0; i < start.size(); ++i)
          poses[t][i] =
              integrate_unicycle(poses[t][i], coverage_command(cp, teams[t]->sums(i)), 0.5);
      }
      for (std::size_t t = 1; t < teams.size(); ++t) {
        for (std::size_t i = 0; i < start.size(); ++i) {
          ASSERT_EQ(teams[t]->sums(i).a1, teams[0]->sums(i).a1)
              << t + 1 << " threads, step " << step;
          ASSERT_EQ(teams[t]->sums(i).a2, teams[0]->sums(i).a2)
              << t + 1 << " threads, step " << step;
          ASSERT_EQ(teams[t]->own_map(i).error(), teams[0]->own_map(i).error());
        }
        ASSERT_EQ(teams[t]->global_map().uncovered_cells(),
                  teams[0]->global_map().uncovered_cells());
      }
    }
    // Some cells were covered, so the uncovered counts above compared something.
    EXPECT_LT(teams[0]->global_map().uncovered_cells(), teams[0]->global_map().domain_cells());
    for (std::size_t t = 1; t < teams.size(); ++t) {
      EXPECT_EQ(teams[t]->global_map().values(), teams[0]->global_map().values());
      for (std::size_t i = 0; i < start.size(); ++i)
        EXPECT_EQ(teams[t]->own_map(i).values(), teams[0]->own_map(i).values());
    }
  }
}

}  // namespace
}  // namespace covsim
