// `wmaze plot RUN_FOLDER`: learning curves and paths as PNG and SVG, drawn by gnuplot from the folder's CSV.
#include <chrono>
#include <cstdio>
#include <memory>

#include "cmd_plot.hpp"
#include "report/plot.hpp"

namespace wmaze::app {

void add_plot_command(CLI::App& app, std::function<int()>& run) {
  auto folder = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Draw learning curves (and recorded robot paths) of a run folder and the run folders below it");
  cmd->add_option("folder", *folder, "A run folder (with episodes.csv) or a folder holding run folders")->required();
  cmd->callback([folder, &run] {
    run = [folder] {
      const auto t0 = std::chrono::steady_clock::now();
      const auto files = plot_folder(*folder);
      for (const auto& f : files) std::printf("%s\n", f.string().c_str());
      std::printf("%zu files in %.2f s\n", files.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      return 0;
    };
  });
}

}  // namespace wmaze::app
