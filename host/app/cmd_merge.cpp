// `wmaze merge FOLDER...`: the run folders of the shards of one run (--shard K/N, Slurm array tasks) joined into
// one run folder, the same as the single-process run would have written (host/run/merge.cpp joins the journals;
// the shards' own command then renders the results from the merged journal).
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "run/merge.hpp"
#include "run/progress.hpp"
#include "run/run_options.hpp"
#include "run/trial_engine.hpp"

namespace wmaze::app {

namespace {

namespace fs = std::filesystem;

struct MergeArgs {
  std::vector<std::string> folders;
  std::string out;
};

int merge(const MergeArgs& a) {
  const MergedJournal merged = merge_journals(a.folders, a.out);
  const fs::path& out = merged.folder;
  const nlohmann::json& command = merged.command;
  // The command itself renders the results from the merged journal: its command line, resuming that folder.
  std::vector<std::string> args{"wmaze"};
  for (const nlohmann::json& arg : command.at("argv")) args.push_back(arg.get<std::string>());
  args.emplace_back("--resume");
  args.push_back(out.string());
  CLI::App app{"wmaze (merge)"};
  bool quiet = false;
  app.add_flag("--quiet", quiet);  // as wmaze's own (main.cpp)
  app.fallthrough();
  std::function<int()> run;
  add_train_command(app, run);
  add_sweep_command(app, run);
  add_reproduce_command(app, run);
  std::vector<char*> argv;
  for (std::string& s : args) argv.push_back(s.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    throw UsageError("merge: the shards' command line does not parse here: " + std::string(e.what()));
  }
  if (!run) throw UsageError("merge: the shards' command line names no command");
  if (quiet) ProgressBar::set_quiet(true);
  std::fprintf(stderr, "wmaze merge: %zu shards of wmaze %s into %s\n", merged.shards,
               command.at("command").get<std::string>().c_str(), out.string().c_str());
  return run();
}

}  // namespace

void add_merge_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<MergeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Join the run folders of the shards of one run (--shard K/N) into one run folder and print its results");
  cmd->add_option("folders", args->folders, "The shard folders (every shard of the run once)")->required();
  cmd->add_option("--out", args->out, "Merged run folder (default: runs/<command>-<UTC time>)");
  cmd->callback([args, &run_fn] { run_fn = [args] { return merge(*args); }; });
}

}  // namespace wmaze::app
