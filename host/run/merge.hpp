// `wmaze merge`'s first half: the journals of the shards of one run checked and joined into one run folder's journal.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace wmaze::app {

struct MergedJournal {
  std::filesystem::path folder;  // the merged run folder: its journal holds every trial
  nlohmann::json command;        // its command.json (the shards' command line, as one process)
  std::size_t shards = 0;
};

// Reads the shard folders, refuses (UsageError naming the folder and what differs) shards of different commands,
// parameters, versions or shard counts, missing, repeated or partial shards and records of another shard; then
// writes the merged journal into `out` (empty: runs/<command>-<UTC time>).
[[nodiscard]] MergedJournal merge_journals(const std::vector<std::string>& folders, const std::string& out);

}  // namespace wmaze::app
