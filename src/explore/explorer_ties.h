#pragma once
// Thresholds on travel, turn and elapsed time in the explorer's parts compare with a tolerance
// far below anything physical: the driver's poses and times carry rounding (a 0.5 m/s robot
// scanning at 10 Hz meets the 0.2 m travel rule exactly every 4th scan; ROS stamps are whole
// nanoseconds), and which side of a tie the rounding falls on must not decide which scans are
// mapped or when a cycle runs.
namespace hilbert_explorer::detail {
constexpr double kTieLengthM = 1e-6;
constexpr double kTieAngleRad = 1e-6;
constexpr double kTieTimeS = 1e-6;
}  // namespace hilbert_explorer::detail
