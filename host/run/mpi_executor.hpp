// wmaze-mpi's ranks: rank 0 runs the command as wmaze does and hands the trials to the other ranks
// (docs/cluster.md §4); the others run what they are given until told to quit. Needs MPI_Init first.
#pragma once

#include <memory>
#include <string>

namespace wmaze::app {

class MpiExecutor;

// Rank 0: while it lives, the trial engine's units go to every rank (and this rank's own threads).
class MpiRoot {
 public:
  explicit MpiRoot(int ranks);
  ~MpiRoot();
  MpiRoot(const MpiRoot&) = delete;
  MpiRoot& operator=(const MpiRoot&) = delete;

  // Tells the other ranks to quit and takes the executor out of the trial engine (once; the destructor does it
  // if not done).
  void finish();
  // Whether any trial ran, and "rank 0 412, rank 1 488": who ran how many.
  [[nodiscard]] bool ran_any() const;
  [[nodiscard]] std::string shares() const;

 private:
  std::shared_ptr<MpiExecutor> executor_;
  bool finished_ = false;
};

// Ranks 1..N-1: runs the units rank 0 sends until it says quit; returns the exit code.
int run_mpi_worker();

}  // namespace wmaze::app
