// clastic::mpi round-robin batches: run on 1 rank and under mpirun -np 2 / 3 (tests/CMakeLists).
// Every rank must end with every item's record, in item order, whatever the rank count; items
// are computed from their index only, so the expected value is known in closed form.
#include "clastic/core/mpi.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>

#include <mpi.h>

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
  for (std::size_t k = 0; k < n; ++k)
    EXPECT_EQ(all[k], std::string(3 * k, char('a' + k)));
}

TEST(Mpi, OwnershipPartitionsTheItems) {
  // Each item has exactly one owner: the ownership flags summed over the ranks by MPI itself
  // (not by combine(), which copies the owner's bytes and so would give 1 whatever mine() says)
  // are one per item, and the round-robin gives each rank n / size items, or one more.
  const int n = 11;
  std::vector<int> owned(n, 0);
  for (int k = 0; k < n; ++k)
    owned[std::size_t(k)] = clastic::mpi::mine(std::size_t(k)) ? 1 : 0;
  std::vector<int> owners(n, -1);
  MPI_Allreduce(owned.data(), owners.data(), n, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  for (int k = 0; k < n; ++k)
    EXPECT_EQ(owners[std::size_t(k)], 1) << "item " << k;
  int mine = 0;
  for (int o : owned)
    mine += o;
  const int ranks = clastic::mpi::size(), r = clastic::mpi::rank();
  EXPECT_EQ(mine, n / ranks + (r < n % ranks ? 1 : 0)) << "rank " << r << " of " << ranks;
}

// The rank count is the one ctest launched (CLASTIC_EXPECT_RANKS, set by core.mpi_ranks_N; 1
// without it): an mpirun of another MPI library starts N singletons of one rank each, and every
// test above would pass on them unseen.
TEST(Mpi, RunsOnTheLaunchedRankCount) {
  const char* expect = std::getenv("CLASTIC_EXPECT_RANKS");
  const int n = expect ? std::atoi(expect) : 1;
  ASSERT_GE(n, 1) << "CLASTIC_EXPECT_RANKS=" << expect;
  EXPECT_EQ(clastic::mpi::size(), n);
  int world = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &world);
  EXPECT_EQ(world, n);
  EXPECT_GE(clastic::mpi::rank(), 0);
  EXPECT_LT(clastic::mpi::rank(), n);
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
