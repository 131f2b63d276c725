// clastic::mpi round-robin batches: run on 1 rank and under mpirun -np 2 / 3 (tests/CMakeLists).
// Every rank must end with every item's record, in item order, whatever the rank count; items
// are computed from their index only, so the expected value is known in closed form.
#include "clastic/core/mpi.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

struct Item {
  std::uint64_t k;
  double value;
  std::int32_t owner;
};

TEST(Mpi, CombineGivesEveryRankEveryItemInOrder) {
  for (std::size_t n : {0u, 1u, 2u, 5u, 17u}) {
    std::vector<Item> items(n, Item{0, 0, -1});
    for (std::size_t k = 0; k < n; ++k)
      if (clastic::mpi::mine(k)) items[k] = Item{k, 1.5 * double(k) + 0.25, clastic::mpi::rank()};
    clastic::mpi::combine(items);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_EQ(items[k].k, k);
      EXPECT_EQ(items[k].value, 1.5 * double(k) + 0.25);
      EXPECT_EQ(items[k].owner, int(k % std::size_t(clastic::mpi::size())));
    }
  }
}

TEST(Mpi, CombineBytesKeepsLengthsAndOrder) {
  const std::size_t n = 7;
  std::vector<std::string> items(n);
  for (std::size_t k = 0; k < n; ++k)
    if (clastic::mpi::mine(k)) items[k] = std::string(3 * k, char('a' + k)); // item 0 is empty
  const auto all = clastic::mpi::combine_bytes(items);
  ASSERT_EQ(all.size(), n);
  for (std::size_t k = 0; k < n; ++k) EXPECT_EQ(all[k], std::string(3 * k, char('a' + k)));
}

TEST(Mpi, OwnershipPartitionsTheItems) {
  // Each item has exactly one owner: summing ownership over ranks gives one per item.
  std::vector<std::int32_t> owned(11, 0);
  for (std::size_t k = 0; k < owned.size(); ++k) owned[k] = clastic::mpi::mine(k) ? 1 : 0;
  std::vector<std::int32_t> seen = owned;
  clastic::mpi::combine(seen); // owner's flag (1) lands at each item
  for (auto s : seen) EXPECT_EQ(s, 1);
}

} // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  clastic::mpi::Session session;
  // Only rank 0 prints, so the ctest log is readable.
  if (clastic::mpi::rank() != 0) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  const int rc = RUN_ALL_TESTS();
  return rc;
}
