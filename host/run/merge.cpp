// Joining the journals of the shards of one run (--shard K/N, Slurm array tasks) into one: the shards must be of one
// command line, one program version and one shard count, each complete, none missing and none twice.
#include "run/merge.hpp"

#include <map>

#include "run/journal.hpp"
#include "run/trial_engine.hpp"

namespace wmaze::app {

namespace {

namespace fs = std::filesystem;

struct ShardFolder {
  fs::path folder;
  nlohmann::json command;
  Shard shard;
  std::map<std::string, nlohmann::json> stages;  // stage name -> STAGE.json
};

nlohmann::json read_json(const fs::path& p, const fs::path& folder) {
  try {
    return nlohmann::json::parse(read_file(p));
  } catch (const std::exception& e) {
    throw UsageError("merge: " + folder.string() + ": " + p.string() + " is missing or not JSON (" + e.what() + ")");
  }
}

ShardFolder load(const fs::path& folder) {
  ShardFolder s;
  s.folder = folder;
  std::error_code ec;
  if (!fs::exists(journal_files::command(folder), ec)) {
    throw UsageError("merge: " + folder.string() + ": not a journaled run folder (no journal/command.json)");
  }
  s.command = read_json(journal_files::command(folder), folder);
  if (s.command.value("format", "") != journal_files::format()) {
    throw UsageError("merge: " + folder.string() + ": its journal is of format " +
                     s.command.value("format", nlohmann::json()).dump() + ", this build reads \"" +
                     journal_files::format() + "\" only (merge it with the build that wrote it)");
  }
  s.shard = {s.command.at("shard").at("index").get<int>(), s.command.at("shard").at("count").get<int>()};
  for (const auto& entry : fs::directory_iterator(journal_files::dir(folder))) {
    const fs::path& p = entry.path();
    if (p.extension() != ".json" || p.filename() == "command.json" || p.filename() == "status.json") continue;
    s.stages[p.stem().string()] = read_json(p, folder);
  }
  return s;
}

// The first argument where two command lines differ, in words.
std::string argv_difference(const nlohmann::json& a, const nlohmann::json& b) {
  for (std::size_t i = 0; i < std::max(a.size(), b.size()); ++i) {
    const std::string x = i < a.size() ? a[i].get<std::string>() : "(nothing)";
    const std::string y = i < b.size() ? b[i].get<std::string>() : "(nothing)";
    if (x != y) return "argument " + std::to_string(i + 1) + ": " + x + " vs " + y;
  }
  return "the same arguments";
}

// The same command line, program, journal format, shard count and stages in every shard.
void check_same_run(const std::vector<ShardFolder>& shards) {
  const ShardFolder& first = shards.front();
  for (const ShardFolder& s : shards) {
    const auto same = [&](const char* field, const char* what) {
      if (s.command.at(field) != first.command.at(field)) {
        throw UsageError("merge: " + s.folder.string() + " and " + first.folder.string() + " are shards of different " +
                         what + " (" + s.command.at(field).dump() + " vs " + first.command.at(field).dump() + ")");
      }
    };
    same("format", "journal formats");
    same("command", "commands");
    same("version", "program versions");
    if (s.command.at("argv") != first.command.at("argv")) {
      throw UsageError("merge: " + s.folder.string() + " and " + first.folder.string() +
                       " are shards of runs with different parameters (" +
                       argv_difference(s.command.at("argv"), first.command.at("argv")) + ")");
    }
    if (s.shard.count != first.shard.count) {
      throw UsageError("merge: " + s.folder.string() + " is a shard of " + std::to_string(s.shard.count) + ", " +
                       first.folder.string() + " of " + std::to_string(first.shard.count));
    }
    if (s.stages.size() != first.stages.size()) {
      throw UsageError("merge: " + s.folder.string() + " ran " + std::to_string(s.stages.size()) + " stages, " +
                       first.folder.string() + " " + std::to_string(first.stages.size()) + " (is one of them unfinished?)");
    }
    for (const auto& [name, stage] : first.stages) {
      const auto it = s.stages.find(name);
      if (it == s.stages.end()) throw UsageError("merge: " + s.folder.string() + " has no stage " + name);
      if (it->second.at("identity") != stage.at("identity")) {
        throw UsageError("merge: " + s.folder.string() + " and " + first.folder.string() +
                         " ran stage " + name + " with different parameters or scenario files");
      }
    }
  }
}

// Every shard of the count once.
void check_complete_set(const std::vector<ShardFolder>& shards) {
  const ShardFolder& first = shards.front();
  const int count = first.shard.count;
  std::map<int, const ShardFolder*> by_index;
  for (const ShardFolder& s : shards) {
    const auto [it, fresh] = by_index.emplace(s.shard.index, &s);
    if (!fresh) {
      throw UsageError("merge: shard " + s.shard.text() + " given twice: " + it->second->folder.string() + " and " +
                       s.folder.string());
    }
  }
  std::string missing;
  for (int k = 0; k < count; ++k) {
    if (!by_index.contains(k)) missing += (missing.empty() ? "" : ", ") + Shard{k, count}.text();
  }
  if (!missing.empty()) throw UsageError("merge: shard(s) " + missing + " missing");

}

// Every stage's records in unit order; each shard must hold all of its units, and only its own.
std::map<std::string, std::vector<std::string>> stage_records(const std::vector<ShardFolder>& shards) {
  const ShardFolder& first = shards.front();
  const int count = first.shard.count;
  std::map<std::string, std::vector<std::string>> records;  // stage -> payloads in unit order
  for (const auto& [name, stage] : first.stages) {
    const nlohmann::json& cells = stage.at("identity").at("cells");
    std::vector<std::size_t> first_unit;
    std::size_t units = 0;
    for (const nlohmann::json& c : cells) {
      first_unit.push_back(units);
      units += c.at("trials").get<std::size_t>();
    }
    std::vector<std::string> ordered(units);
    std::vector<bool> seen(units, false);
    for (const ShardFolder& s : shards) {
      std::size_t own = 0;
      for (std::size_t u = 0; u < units; ++u) own += u % static_cast<std::size_t>(count) == static_cast<std::size_t>(s.shard.index) ? 1 : 0;
      std::size_t held = 0;
      for (std::string& payload : JournalLog::read_valid(journal_files::log(s.folder, name), false)) {
        const TrialRecord r = read_trial_record(payload);
        const auto c = static_cast<std::size_t>(r.cell);
        const auto t = static_cast<std::size_t>(r.trial);
        if (c >= cells.size() || t >= cells[c].at("trials").get<std::size_t>()) {
          throw UsageError("merge: " + s.folder.string() + ": stage " + name + " holds a record of cell " +
                           std::to_string(c) + " trial " + std::to_string(t) + " that the run does not have");
        }
        const std::size_t u = first_unit[c] + t;
        if (u % static_cast<std::size_t>(count) != static_cast<std::size_t>(s.shard.index)) {
          throw UsageError("merge: " + s.folder.string() + ": stage " + name + " holds trial " + std::to_string(t) +
                           " of cell " + std::to_string(c) + ", which belongs to another shard");
        }
        if (!seen[u]) ++held;
        seen[u] = true;
        ordered[u] = std::move(payload);
      }
      if (held < own) {
        throw UsageError("merge: shard " + s.shard.text() + " (" + s.folder.string() + ") is partial: " +
                         std::to_string(held) + " of its " + std::to_string(own) + " trials of stage " + name +
                         "; finish it with --resume " + s.folder.string());
      }
    }
    records[name] = std::move(ordered);
  }

  return records;
}

}  // namespace

MergedJournal merge_journals(const std::vector<std::string>& folders, const std::string& out_arg) {
  if (folders.empty()) throw UsageError("merge: name the shard folders");
  std::vector<ShardFolder> shards;
  for (const std::string& f : folders) shards.push_back(load(f));
  check_same_run(shards);
  check_complete_set(shards);
  std::map<std::string, std::vector<std::string>> records = stage_records(shards);
  const ShardFolder& first = shards.front();
  // The merged folder: one journal holding every trial, then the command itself renders the results from it.
  const fs::path out = journaled_folder(JournalOptions{}, out_arg, first.command.at("command").get<std::string>());
  fs::create_directories(journal_files::dir(out));
  nlohmann::json command = first.command;
  command["shard"] = {{"index", 0}, {"count", 1}};
  for (const auto& [name, stage] : first.stages) {
    write_file_durably(journal_files::stage(out, name), stage.dump(2) + "\n");
    JournalLog log(journal_files::log(out, name));
    for (const std::string& payload : records[name]) log.append(payload);
  }
  write_file_durably(journal_files::command(out), command.dump(2) + "\n");

  return {out, command, shards.size()};
}

}  // namespace wmaze::app
