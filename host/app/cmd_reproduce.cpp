// `wmaze reproduce ID`: the command's options; the experiments are in host/reproduce (the catalogue).
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "commands.hpp"
#include "reproduce/catalogue.hpp"
#include "reproduce/reproduce.hpp"
#include "run/journal.hpp"
#include "run/trial_engine.hpp"

namespace wmaze::app {

namespace {

struct ReproduceArgs {
  ReproduceRequest request;
  bool list = false;  // --list: print the catalogue
  bool json = false;
};

// --json: the report goes to stderr while the experiments run, then their tables.json (what every run writes)
// to stdout, so that stdout is one JSON document.
int reproduce_as_json(const ReproduceRequest& a) {
  ReproduceRequest b = a;
  if (a.journal.resume.empty()) b.out = journaled_folder(a.journal, a.out, "reproduce-" + a.id).string();
  std::fflush(stdout);
  const int saved = ::dup(STDOUT_FILENO);
  ::dup2(STDERR_FILENO, STDOUT_FILENO);
  const auto restore = [saved] {
    std::fflush(stdout);
    ::dup2(saved, STDOUT_FILENO);
    ::close(saved);
  };
  int code = 0;
  try {
    code = run_reproduce(b);
  } catch (...) {
    restore();
    throw;
  }
  restore();
  if (code != 0) return code;
  const auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
  };
  const std::filesystem::path folder(a.journal.resume.empty() ? b.out : a.journal.resume);
  if (!std::filesystem::exists(folder / "tables.json")) {  // a shard: its trials only
    std::printf("%s\n", nlohmann::json{{"folder", folder.string()}, {"shard", a.journal.shard}}.dump(2).c_str());
    return 0;
  }
  nlohmann::json out;
  const std::vector<std::string> ids = experiments_of(a.id);
  if (ids.size() > 1 && find_in_catalogue(ids.front())->own_folder) {  // a group whose members write their own
    out = nlohmann::json::array();
    for (const std::string& id : ids) out.push_back(read(folder / id / "tables.json"));
  } else {
    out = read(folder / "tables.json");
  }
  std::printf("%s\n", nlohmann::json{{"folder", folder.string()}, {"tables", out}}.dump(2).c_str());
  return 0;
}

int reproduce(const ReproduceArgs& a) {
  if (a.list) {
    print_catalogue(a.json, measured_times(a.request.base));
    return 0;
  }
  return a.json ? reproduce_as_json(a.request) : run_reproduce(a.request);
}

}  // namespace

void add_reproduce_command(CLI::App& app, std::function<int()>& run_fn) {
  auto args = std::make_shared<ReproduceArgs>();
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "Run an experiment of the thesis (or a group of them) and print ours beside its table or figures");
  std::string ids_help = "An experiment or a group (--list describes each):";
  for (const std::string& n : catalogue_names()) ids_help += " " + n;
  cmd->add_option("id", args->request.id, ids_help)->check(CLI::IsMember(catalogue_names()));
  cmd->add_flag("--list", args->list, "List the experiments and groups: thesis reference, what each runs, its last wall time here");
  cmd->add_flag("--json", args->json,
                "Print the results (the run folder's tables.json) as JSON on stdout, the report on stderr; with --list, "
                "the catalogue");
  cmd->add_option("--trials", args->request.trials, "Trials per cell (default: as the thesis, 25; place-cells 8)")
      ->check(cli::range(1, 100000));
  add_run_options(*cmd, args->request.base, {"scenario", "seed", "threads", "coding", "mu", "som-epochs", "cache-dir", "no-cache"});
  cmd->add_option("--out", args->request.out, "Run folder (default: runs/reproduce-ID-<UTC time>)");
  cmd->add_flag("--sil", args->request.sil,
                "lab-*: also run the rendered-camera trials over the SIL links (wmaze-sim's ptys and camera socket)");
  add_journal_options(*cmd, args->request.journal);
  view::add_view_options(*cmd, args->request.view);
  cmd->callback([args, &run_fn] { run_fn = [args] { return run_journaled([args] { return reproduce(*args); }); }; });
}

}  // namespace wmaze::app
