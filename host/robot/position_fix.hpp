// robot::WallPositionFix: the thesis' position fix between episodes (§3.3) on the ARCOS client's sonar and odometry:
// turn to 135 deg, drive to a wall, follow it into the corner, fix the pose from the sonars, drive to the next start.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include "experiment/robot.hpp"
#include "robot/arcos_client.hpp"

namespace wmaze::robot {

// The arena's bounding box (the host knows it from the scenario), metres in the arena frame.
struct ArenaBox {
  double x_min = 0.0;
  double y_min = 0.0;
  double x_max = 0.0;
  double y_max = 0.0;
};

// The arena pose the host believes in: a pose it was told or fixed (the anchor) plus the odometry since.
class PoseEstimate {
 public:
  // From now on the robot is at `pose` while its odometry reads `odometry`.
  void reset(const experiment::Pose& pose, const ArcosState& odometry);
  [[nodiscard]] experiment::Pose pose(const ArcosState& odometry) const;
  [[nodiscard]] const experiment::Pose& anchor() const { return anchor_; }

 private:
  experiment::Pose anchor_{};
  double odom_x0_ = 0.0, odom_y0_ = 0.0, odom_th0_ = 0.0;
};

// Which side of the robot the followed wall is on.
enum class WallSide { kLeft, kRight };

// A wall seen by two discs that look at it side on (#0/#15 left, #7/#8 right): the robot centre's perpendicular
// distance to it and the heading relative to the wall's direction (positive = turned left, counter-clockwise).
// Within a disc's 30 deg cone the nearest echo is the perpendicular foot, so each range is the disc's own
// perpendicular distance; the two discs 0.226 m apart along the body give the angle.
struct SideWall {
  double distance_m = 0.0;
  double heading_rad = 0.0;
};
// nullopt when a range is missing (infinite, or at the sonars' maximum) or the pair is inconsistent.
[[nodiscard]] std::optional<SideWall> side_wall(const std::array<double, kSonarDiscs>& sonar_m, WallSide side,
                                                double max_range_m = 4.9);
// Perpendicular distance from the robot centre to the wall ahead (normal to the followed one), from the two
// front discs #3/#4, given the heading relative to the followed wall. nullopt without both readings.
[[nodiscard]] std::optional<double> front_wall_m(const std::array<double, kSonarDiscs>& sonar_m, double heading_rad,
                                                 double max_range_m = 4.9);
// One side-disc reading: where the disc was (any fixed frame, here the estimate's) and its range, which is its
// perpendicular distance to the wall.
struct WallSample {
  double x_m = 0.0;
  double y_m = 0.0;
  double range_m = 0.0;
};
// The wall line n . X = offset, n = (cos normal, sin normal) pointing from the robot towards the wall.
struct WallLine {
  double normal_rad = 0.0;
  double offset_m = 0.0;
  double spread_m = 0.0;   // how far along the wall the samples reach (the fit's baseline)
  double rms_m = 0.0;      // residual
};
// Least squares of the ranges against the disc positions (Gauss-Newton from normal0_rad); nullopt with fewer
// than 3 samples. Along a followed wall the baseline is metres, not the 0.226 m between two discs.
[[nodiscard]] std::optional<WallLine> fit_wall_line(const std::vector<WallSample>& samples, double normal0_rad);

// The side the wall met on the way at the fix heading is on: the shorter of the left-front (#1, #2) and the
// right-front (#5, #6) discs.
[[nodiscard]] WallSide wall_side_ahead(const std::array<double, kSonarDiscs>& sonar_m);

// The corner a fix heading leads to and the followed wall's direction, in the arena frame.
struct CornerGeometry {
  double corner_x_m = 0.0;
  double corner_y_m = 0.0;
  double travel_rad = 0.0;  // the heading along the followed wall towards the corner
  // Unit vector from the robot towards the followed wall.
  double side_nx = 0.0, side_ny = 0.0;
};
// fix_heading_rad: one of the diagonals (135 deg in the thesis: the corner at x_min, y_max). Following a wall
// on the left means the wall ahead was to the left of the fix heading: travel = fix heading - 45 deg.
[[nodiscard]] CornerGeometry corner_geometry(const ArenaBox& arena, double fix_heading_rad, WallSide side);
// The arena pose in the corner from the two wall distances and the heading relative to the followed wall.
[[nodiscard]] experiment::Pose pose_in_corner(const CornerGeometry& corner, double side_m, double front_m,
                                              double heading_rad);

struct WallFixOptions {
  double fix_heading_rad = 2.356194490192345;  // 135 deg (§3.3)
  double travel_mps = 0.5;        // towards the wall and to the next start
  double follow_mps = 0.3;        // along the wall
  double turn_rps = 0.5;          // fastest turn in place
  double heading_tolerance_rad = 0.0087;  // 0.5 deg: a turn is done
  double wall_stop_m = 0.6;       // stop when a front disc (#1-#6) reads this
  double follow_distance_m = 0.6; // centre to the followed wall
  double corner_stop_m = 0.55;    // front wall distance (centre) at which the follow stops
  double aligned_rad = 0.035;     // 2 deg: in the corner, re-measure after correcting the heading until within this
  double follow_align_rad = 0.087;  // 5 deg: parallel enough to start following
  double arrive_m = 0.01;         // the next start is reached
  int rest_sweeps = 3;            // sonar sweeps averaged at rest in the corner
  double min_fit_spread_m = 0.8;  // below this the wall's direction comes from the two side discs alone
  double max_s = 240.0;           // robot time one fix may take
};

// What one fix found.
struct WallFixResult {
  experiment::Pose fixed{};      // the pose the sonars gave in the corner
  int wall_samples = 0;          // side readings the wall's line was fitted to
  double wall_baseline_m = 0.0;  // how far along the wall they reached (0.226 m: the two side discs alone)
  experiment::Pose before{};     // the estimate just before the fix replaced it
  WallSide side = WallSide::kLeft;
  double robot_s = 0.0;          // robot time of the whole behaviour (fix and the drive to the start)
  double fix_robot_s = 0.0;      // of the fix alone (until the pose was fixed)
};

class PositionFixError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Runs the behaviour on an ARCOS client. `wait_sips(n)` waits n SIPs (with the robot's reconnect handling);
// the estimate is read and, once the corner gives a fix, reset through `estimate`.
class WallPositionFix {
 public:
  WallPositionFix(ArcosClient& arcos, std::function<void(int)> wait_sips, ArenaBox arena, WallFixOptions options = {});

  // Turn, wall, corner, fix (the estimate is reset to the fixed pose); then drive to `next_start`.
  // Throws PositionFixError when no wall or corner is found within max_s of robot time.
  WallFixResult run(PoseEstimate& estimate, const experiment::Pose& next_start);
  // The fix alone (no drive to a start), for tests and the first placement.
  WallFixResult fix(PoseEstimate& estimate);

 private:
  [[nodiscard]] experiment::Pose est() const { return estimate_->pose(arcos_->state()); }
  void sip();
  void halt();
  void turn_to(double heading_rad);
  // Waits until each disc in `discs` has a reading taken at rest (after the current SIP).
  void fresh(std::initializer_list<int> discs);
  void approach();
  SideWall align(WallSide side);
  void follow(WallSide side);
  // Adds the readings of the side pair that arrived in this SIP (disc positions from the estimate between
  // `previous`, the pose at the SIP before, and now).
  void sample_side(WallSide side, std::uint64_t since_sip, const experiment::Pose& previous);
  // The followed wall relative to the robot now: from the line fit when the samples reach far enough.
  [[nodiscard]] std::optional<SideWall> measured_wall(WallSide side);
  void drive_to(const experiment::Pose& target);
  void check_time(const char* phase) const;

  ArcosClient* arcos_;
  std::function<void(int)> wait_sips_;
  ArenaBox arena_;
  WallFixOptions options_;
  PoseEstimate* estimate_ = nullptr;
  double t0_ = 0.0;
  std::vector<WallSample> samples_;  // side readings along the followed wall
  double baseline_m_ = 0.0;          // of the last measured_wall: the fit's spread, or the two discs' 0.226 m
};

}  // namespace wmaze::robot
