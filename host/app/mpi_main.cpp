// wmaze-mpi: wmaze's trial-running commands (train, sweep, reproduce) across MPI ranks. Rank 0 runs the command
// as wmaze does, with its own threads, and hands the trials out one at a time to the other ranks as they become
// free; every result comes back to rank 0, which journals it and writes the one run folder. The results are the
// single-process run's, byte for byte (a trial depends on the seed and its number only). Plain wmaze does not
// link MPI.
//   mpirun -np 4 build/bin/wmaze-mpi sweep --grid lambda=0.7,0.83,0.95 --trials 25
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>

#include "cli/number_options.hpp"
#include "cli/parse.hpp"
#include "cli/version.hpp"
#include "commands.hpp"
#include "run/progress.hpp"
#include "run/run_options.hpp"
#include "sim/world/scenario.hpp"
#include "run/mpi_executor.hpp"

namespace {

int root_rank(int argc, char** argv) {
  CLI::App app{"wmaze-mpi - wmaze train, sweep and reproduce with the trials handed out to MPI ranks "
               "(mpirun -np N wmaze-mpi COMMAND ...; docs/cluster.md)"};
  app.set_version_flag("--version", wmaze::cli::version_line("wmaze-mpi"));
  app.require_subcommand(1, 1);
  bool quiet = false;
  app.add_flag("--quiet", quiet, "No progress bar or progress lines on stderr");
  app.fallthrough();
  std::function<int()> run;
  wmaze::app::add_train_command(app, run);
  wmaze::app::add_sweep_command(app, run);
  wmaze::app::add_reproduce_command(app, run);
  wmaze::cli::check_numbers(app);
  if (const auto code = wmaze::cli::parse_or_exit(app, argc, argv)) return *code;
  wmaze::app::ProgressBar::set_quiet(quiet);
  try {
    return run();
  } catch (const wmaze::world::ScenarioError& e) {
    std::fprintf(stderr, "wmaze-mpi: %s\n", e.what());
    return 2;
  } catch (const wmaze::app::UsageError& e) {
    std::fprintf(stderr, "wmaze-mpi: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wmaze-mpi: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0;
  int ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  int code = 0;
  if (rank == 0) {
    wmaze::app::MpiRoot root(ranks);
    code = root_rank(argc, argv);
    root.finish();
    if (ranks > 1 && root.ran_any() && (!wmaze::app::ProgressBar::quiet() || std::getenv("WMAZE_MPI_SHARES") != nullptr)) {
      std::fprintf(stderr, "wmaze-mpi: %d ranks; trials run by %s\n", ranks, root.shares().c_str());
    }
  } else {
    code = wmaze::app::run_mpi_worker();
  }
  MPI_Finalize();
  return code;
}
