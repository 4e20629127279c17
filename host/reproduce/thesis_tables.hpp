// The thesis' published results (Tables 4.3-4.7 of §4.2.1), as data to print beside ours.
#pragma once

#include <array>

namespace wmaze::app::thesis {

inline constexpr std::array<double, 2> kExplorations = {0.05, 0.10};
inline constexpr std::array<double, 3> kLearningRates = {0.001, 0.01, 0.1};
inline constexpr std::array<double, 6> kLambdas = {0.70, 0.75, 0.80, 0.85, 0.90, 0.95};

// [exploration][learning rate][lambda]: mean moves per evaluation episode over 25 trials.
using SweepTable = std::array<std::array<std::array<double, 6>, 3>, 2>;

// Table 4.3, 20 x 20 SOM.
inline constexpr SweepTable kTable43 = {{
    {{{21.5, 18.3, 16.8, 14.3, 13.7, 14.8}, {16.0, 16.8, 13.8, 13.6, 15.0, 15.5}, {20.2, 20.8, 21.6, 20.1, 18.4, 32.9}}},
    {{{20.8, 22.2, 17.3, 18.0, 13.1, 15.6}, {16.4, 15.7, 16.2, 15.0, 17.4, 16.9}, {18.5, 22.4, 20.6, 18.7, 19.2, 33.7}}},
}};

// Table 4.4, 8 x 8 SOM.
inline constexpr SweepTable kTable44 = {{
    {{{18.0, 16.9, 15.1, 12.7, 11.5, 11.6}, {17.1, 15.5, 13.9, 14.7, 13.0, 14.8}, {15.2, 16.4, 17.4, 15.9, 15.3, 33.4}}},
    {{{22.5, 18.9, 13.9, 15.1, 12.7, 11.9}, {15.1, 14.1, 12.9, 13.6, 14.4, 14.1}, {17.5, 14.4, 15.6, 17.0, 16.3, 33.7}}},
}};

// Table 4.5: start variability (±0.5 m, ±5 deg) vs none.
inline constexpr double kStartNoiseWith = 17.12;
inline constexpr double kStartNoiseWithout = 13.4;
// Table 4.6: constant goal reward vs the original.
inline constexpr double kConstantReward = 11.9;
inline constexpr double kOriginalReward = 13.4;
// Table 4.7: 4 x 4 SOM x 20 place cells vs the 8 x 8 SOM alone (1,000 + 1,000 episodes, 8 trials).
inline constexpr double kPlaceCellsWith = 16.6;
inline constexpr double kPlaceCellsWithout = 19.1;
// §4.2.1.1: the unstable cell (alpha 0.1, lambda 0.95) sits at the untrained level, about 33 moves.
inline constexpr double kUntrainedLevel = 33.0;

}  // namespace wmaze::app::thesis
