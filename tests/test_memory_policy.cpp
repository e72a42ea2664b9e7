// solve/MemoryPolicy.h: the GLIBC_TUNABLES a program restarts with for huge pages, and
// that the CLI's result does not depend on them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "TestPaths.h"
#include "solve/MemoryPolicy.h"

using namespace quadcage;
using namespace quadcage::test;

TEST(MemoryPolicy, HugePageTunableIsAddedOnceAndNeverOverridesTheUsers) {
  EXPECT_EQ(tunablesWithHugePages(nullptr), std::optional<std::string>("glibc.malloc.hugetlb=1"));
  EXPECT_EQ(tunablesWithHugePages(""), std::optional<std::string>("glibc.malloc.hugetlb=1"));
  EXPECT_EQ(tunablesWithHugePages("glibc.malloc.arena_max=2"),
            std::optional<std::string>("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=1"));
  // Already set (by the user, or by the restart itself): left as it is.
  EXPECT_FALSE(tunablesWithHugePages("glibc.malloc.hugetlb=1").has_value());
  EXPECT_FALSE(tunablesWithHugePages("glibc.malloc.hugetlb=0").has_value());
  EXPECT_FALSE(tunablesWithHugePages("glibc.malloc.arena_max=2:glibc.malloc.hugetlb=2").has_value());
  // A name that only starts like it is another tunable.
  EXPECT_EQ(tunablesWithHugePages("glibc.malloc.hugetlbx=1"),
            std::optional<std::string>("glibc.malloc.hugetlbx=1:glibc.malloc.hugetlb=1"));
}

// The restarted CLI (huge pages) and the one told not to restart write the same cage and
// the same report, seconds aside.
TEST(MemoryPolicy, CliCageIsTheSameWithAndWithoutHugePages) {
  const std::string dir = scratchDir("MemoryPolicyCli");
  auto run = [&](const std::string& env, const std::string& name) {
    const std::string cage = dir + "/" + name + ".obj", report = dir + "/" + name + ".json";
    std::string text;
    EXPECT_EQ(runCommand(env + " '" + cliPath() + "' remesh '" + samplePath("torus.obj") + "' -o '" + cage +
                             "' --faces 600 -q --report '" + report + "' 2>&1",
                         &text),
              0)
        << text;
    nlohmann::json j = nlohmann::json::parse(readFile(report));
    j.erase("seconds");
    j.erase("output");
    j["extraction"].erase("seconds");
    return std::make_pair(readFile(cage), j);
  };
  const auto huge = run("env -u GLIBC_TUNABLES", "huge");
  const auto plain = run("env -u GLIBC_TUNABLES QUADCAGE_HUGE_PAGES=0", "plain");
  EXPECT_FALSE(huge.first.empty());
  EXPECT_EQ(huge.first, plain.first);
  EXPECT_EQ(huge.second, plain.second);
}
