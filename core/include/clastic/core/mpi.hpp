// MPI for batches of independent runs (grain populations, fans of stress-path probes): each
// rank runs the items k with k % size == rank, then every rank gets every item's result.
// The program works the same without mpirun (one rank; MPI's singleton start).
//
// Results are identical for any rank count as long as each item is computed from its own
// inputs only (its seed, its starting state): the combination below copies bytes, it never
// adds floating-point numbers across ranks.
//
// Programs that also link deal.II initialise MPI through deal.II's MPI_InitFinalize in
// `clastic fem`; Session only initialises MPI when nobody has, and only finalises what it
// initialised itself.
#pragma once

#include <cstddef>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

namespace clastic::mpi {

/// RAII: MPI_Init_thread (funneled) if MPI is not initialised yet; MPI_Finalize at the end if
/// this Session initialised it. Create one in a command that distributes work.
class Session {
public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

private:
  bool owner_ = false;
};

/// This process's rank and the number of ranks in MPI_COMM_WORLD (0 and 1 when MPI is not
/// initialised).
[[nodiscard]] int rank();
[[nodiscard]] int size();

/// Whether item k belongs to this rank (round-robin).
[[nodiscard]] inline bool mine(std::size_t k) {
  return static_cast<int>(k % static_cast<std::size_t>(size())) == rank();
}

/// Byte-level exchange behind combine(): `local` holds, in increasing item order, the
/// `item_bytes`-sized records of the items this rank owns among n_items; returns all n_items
/// records in item order on every rank.
[[nodiscard]] std::string allgather_round_robin(const std::string& local, std::size_t n_items,
                                                std::size_t item_bytes);

/// After each rank filled the items it owns (mine(k)), give every rank every item. T must be
/// trivially copyable (a plain result struct). One rank: no-op.
template <class T> void combine(std::vector<T>& items) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (size() <= 1) return;
  std::string local;
  for (std::size_t k = 0; k < items.size(); ++k)
    if (mine(k)) local.append(reinterpret_cast<const char*>(&items[k]), sizeof(T));
  const std::string all = allgather_round_robin(local, items.size(), sizeof(T));
  // No items: data() may be null, and memcpy from or to null is undefined even for 0 bytes
  // (C17 7.24.1; UndefinedBehaviorSanitizer reported it on
  // Mpi.CombineGivesEveryRankEveryItemInOrder).
  if (!all.empty()) std::memcpy(static_cast<void*>(items.data()), all.data(), all.size());
}

/// Variable-length per-item byte strings (e.g. a probe's serialised time series): each rank
/// passes its own items' strings (others empty); every rank gets all of them.
[[nodiscard]] std::vector<std::string> combine_bytes(const std::vector<std::string>& items);

/// Collective barrier (no-op on one rank).
void barrier();

} // namespace clastic::mpi
