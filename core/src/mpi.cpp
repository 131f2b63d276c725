#include "clastic/core/mpi.hpp"

#include "clastic/core/error.hpp"

#include <mpi.h>

#include <cstdint>

namespace clastic::mpi {

namespace {
bool initialised() {
  int flag = 0;
  MPI_Initialized(&flag);
  int done = 0;
  MPI_Finalized(&done);
  return flag && !done;
}
void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw Error(std::string("MPI call failed: ") + what);
}
} // namespace

Session::Session() {
  if (initialised()) return;
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  owner_ = true;
}

Session::~Session() {
  if (owner_ && initialised()) MPI_Finalize();
}

int rank() {
  if (!initialised()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int size() {
  if (!initialised()) return 1;
  int s = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

void barrier() {
  if (size() > 1) check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
}

std::string allgather_round_robin(const std::string& local, std::size_t n_items,
                                  std::size_t item_bytes) {
  const int n = size();
  if (n <= 1) return local;
  // Rank r owns items r, r + n, ...: counts are known to everyone, so no size exchange.
  std::vector<int> counts(n), displs(n);
  std::size_t off = 0;
  for (int r = 0; r < n; ++r) {
    const std::size_t owned = n_items > static_cast<std::size_t>(r) ? (n_items - r + n - 1) / n : 0;
    counts[r] = static_cast<int>(owned * item_bytes);
    displs[r] = static_cast<int>(off);
    off += owned * item_bytes;
  }
  if (local.size() != static_cast<std::size_t>(counts[rank()]))
    throw Error("mpi::allgather_round_robin: this rank passed " + std::to_string(local.size()) +
                " bytes, its items need " + std::to_string(counts[rank()]));
  std::string gathered(off, '\0');
  check(MPI_Allgatherv(local.data(), counts[rank()], MPI_BYTE, gathered.data(), counts.data(),
                       displs.data(), MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  // Rank-major -> item order.
  std::string out(n_items * item_bytes, '\0');
  for (int r = 0; r < n; ++r) {
    std::size_t pos = displs[r];
    for (std::size_t k = r; k < n_items; k += n, pos += item_bytes)
      out.replace(k * item_bytes, item_bytes, gathered, pos, item_bytes);
  }
  return out;
}

std::vector<std::string> combine_bytes(const std::vector<std::string>& items) {
  if (size() <= 1) return items;
  // First the lengths (every rank's own items; zero elsewhere), then the bytes.
  std::vector<std::uint64_t> len(items.size(), 0);
  for (std::size_t k = 0; k < items.size(); ++k)
    if (mine(k)) len[k] = items[k].size();
  combine(len);
  std::string local;
  for (std::size_t k = 0; k < items.size(); ++k)
    if (mine(k)) local += items[k];
  const int n = size();
  std::vector<int> counts(n, 0), displs(n, 0);
  for (std::size_t k = 0; k < items.size(); ++k)
    counts[k % n] += static_cast<int>(len[k]);
  for (int r = 1; r < n; ++r)
    displs[r] = displs[r - 1] + counts[r - 1];
  std::string gathered(static_cast<std::size_t>(displs[n - 1] + counts[n - 1]), '\0');
  check(MPI_Allgatherv(local.data(), counts[rank()], MPI_BYTE, gathered.data(), counts.data(),
                       displs.data(), MPI_BYTE, MPI_COMM_WORLD),
        "MPI_Allgatherv");
  std::vector<std::string> out(items.size());
  std::vector<std::size_t> pos(displs.begin(), displs.end());
  for (std::size_t k = 0; k < items.size(); ++k) {
    const int r = static_cast<int>(k % n);
    out[k] = gathered.substr(pos[r], len[k]);
    pos[r] += len[k];
  }
  return out;
}

} // namespace clastic::mpi
