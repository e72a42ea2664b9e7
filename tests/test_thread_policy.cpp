// solve/ThreadPolicy.h: SerialOpenMpRegions runs the OpenMP regions opened on its thread
// (CHOLMOD's per supernode) on that thread without a team, and leaves every other region
// to libgomp.
#include <gtest/gtest.h>
#include <omp.h>

#include <thread>

#include "solve/ThreadPolicy.h"

using namespace quadcage;

namespace {

struct RegionSeen {
  int level = -1, threads = 0, thread = -1;
  bool callingThread = false;
  long long sum = 0;  // of 0..n-1 over a static loop of the region
};

RegionSeen openRegion(int n) {
  RegionSeen seen;
  const std::thread::id caller = std::this_thread::get_id();
  long long sum = 0;
#pragma omp parallel num_threads(2) reduction(+ : sum)
  {
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) sum += i;
#pragma omp master
    {
      seen.level = omp_get_level();
      seen.threads = omp_get_num_threads();
      seen.thread = omp_get_thread_num();
      seen.callingThread = std::this_thread::get_id() == caller;
    }
  }
  seen.sum = sum;
  return seen;
}

}  // namespace

TEST(ThreadPolicy, SerialRegionsRunOnTheCallingThreadWithoutATeam) {
  const int n = 1000;
  const long long expected = (long long)n * (n - 1) / 2;
  const RegionSeen before = openRegion(n);
  EXPECT_EQ(before.level, 1);  // libgomp's team (one or two threads)
  EXPECT_EQ(before.sum, expected);
  {
    const SerialOpenMpRegions serial;
    const RegionSeen inside = openRegion(n);
    EXPECT_EQ(inside.level, 0);  // no team at all: the body was called directly
    EXPECT_EQ(inside.threads, 1);
    EXPECT_EQ(inside.thread, 0);
    EXPECT_TRUE(inside.callingThread);
    EXPECT_EQ(inside.sum, expected);  // the loop covered the whole range
    {
      const SerialOpenMpRegions nested;
      EXPECT_EQ(openRegion(n).level, 0);
    }
    EXPECT_EQ(openRegion(n).level, 0);  // the outer scope still holds
  }
  const RegionSeen after = openRegion(n);
  EXPECT_EQ(after.level, 1);
  EXPECT_EQ(after.sum, expected);
}

// Within a region the scope leaves libgomp in charge (a direct call there would see the
// enclosing team's thread numbers): the nested region is inactive, one thread, level 2.
TEST(ThreadPolicy, SerialRegionsInsideARegionStayLibgompRegions) {
  const int n = 100;
  int levels[2] = {-1, -1}, threads[2] = {0, 0};
  long long sums[2] = {0, 0};
#pragma omp parallel num_threads(2)
  {
    const int t = omp_get_thread_num();
    const SerialOpenMpRegions serial;
    const RegionSeen seen = openRegion(n);
    if (t < 2) {
      levels[t] = seen.level;
      threads[t] = seen.threads;
      sums[t] = seen.sum;
    }
  }
  const int team = omp_get_dynamic() ? 1 : 2;  // a dynamic team may run on one thread
  for (int t = 0; t < team; ++t) {
    EXPECT_EQ(levels[t], 2) << t;
    EXPECT_EQ(threads[t], 1) << t;
    EXPECT_EQ(sums[t], (long long)n * (n - 1) / 2) << t;
  }
}
