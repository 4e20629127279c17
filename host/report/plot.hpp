// `wmaze plot`: learning curves and robot paths from a run folder's CSV files, drawn by gnuplot (PNG and SVG).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace wmaze::app {

// Plots folder (a run folder with episodes.csv) and, recursively, every run folder below it. Returns the image files
// written. Throws UsageError when nothing there holds an episodes.csv, std::runtime_error when gnuplot fails.
std::vector<std::filesystem::path> plot_folder(const std::filesystem::path& folder);

// One run folder: curves.csv (derived from episodes.csv and any baseline-*/ beside it), learning_curve.{gp,png,svg};
// with paths.csv also paths.{gp,png,svg}.
std::vector<std::filesystem::path> plot_run_folder(const std::filesystem::path& folder);

// Runs gnuplot on folder/script_name from inside folder; std::runtime_error with gnuplot's output when it fails.
void run_gnuplot(const std::filesystem::path& folder, const std::string& script_name);

}  // namespace wmaze::app
