// src/core/huge_pages.cpp: the programs' operator new puts blocks of 4 MiB or more on 2 MiB
// boundaries, where transparent huge pages can back them, keeps what is in them, and leaves
// smaller blocks to malloc with the alignment they ask for.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <vector>

namespace {
bool on_huge_page(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % (std::uintptr_t{2} << 20) == 0; }
}  // namespace

TEST(HugePages, LargeBlocksStartOnAHugePageAndKeepTheirContents) {
  std::vector<double> big(std::size_t{1} << 20, 1.5);  // 8 MiB
  EXPECT_TRUE(on_huge_page(big.data()));
  big.push_back(2.5);  // a new, larger block, the contents moved over
  EXPECT_TRUE(on_huge_page(big.data()));
  EXPECT_EQ(big.front(), 1.5);
  EXPECT_EQ(big.back(), 2.5);
  struct alignas(256) Wide { char c[256]; };
  const auto wide = std::make_unique<Wide[]>(20000);  // 5 MB through the aligned operator new
  EXPECT_TRUE(on_huge_page(wide.get()));
  const auto small = std::make_unique<Wide>();
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(small.get()) % alignof(Wide), 0u);
  std::vector<int> tiny(10, 7);
  EXPECT_EQ(tiny[9], 7);
}
