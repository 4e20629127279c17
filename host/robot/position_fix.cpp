// robot::WallPositionFix: §3.3's funnel into the corner as closed loops on SIPs (odometry holds the headings, the
// side and front sonars measure the walls); the corner geometry as pure functions.
#include "robot/position_fix.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "robot/behaviours.hpp"

namespace wmaze::robot {

namespace {

constexpr double kPi = std::numbers::pi;
double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

struct Pair {
  int front;
  int back;
};
Pair pair_of(WallSide side) { return side == WallSide::kLeft ? Pair{0, 15} : Pair{7, 8}; }

bool valid(double r, double max_range_m) { return std::isfinite(r) && r < max_range_m; }

// The wall's unit normal (robot frame, from the robot towards the wall) for a side wall at heading alpha.
std::array<double, 2> side_normal(WallSide side, double alpha) {
  return side == WallSide::kLeft ? std::array<double, 2>{std::sin(alpha), std::cos(alpha)}
                                 : std::array<double, 2>{-std::sin(alpha), -std::cos(alpha)};
}

double along_normal(const std::array<double, 2>& n, const SonarMount& m) { return n[0] * m.x_m + n[1] * m.y_m; }

}  // namespace

void PoseEstimate::reset(const experiment::Pose& pose, const ArcosState& odometry) {
  anchor_ = pose;
  odom_x0_ = odometry.x_m;
  odom_y0_ = odometry.y_m;
  odom_th0_ = odometry.heading_rad;
}

experiment::Pose PoseEstimate::pose(const ArcosState& s) const {
  const double dx = s.x_m - odom_x0_, dy = s.y_m - odom_y0_;
  // Odometry moves in its own frame; rotate its displacement into the arena by the heading offset at the anchor.
  const double rot = anchor_.heading_rad - odom_th0_;
  const double c = std::cos(rot), sn = std::sin(rot);
  const double th = wrap(anchor_.heading_rad + (s.heading_rad - odom_th0_));
  return {anchor_.x_m + c * dx - sn * dy, anchor_.y_m + sn * dx + c * dy, th};
}

std::optional<SideWall> side_wall(const std::array<double, kSonarDiscs>& r, WallSide side, double max_range_m) {
  const Pair p = pair_of(side);
  const double rf = r[static_cast<std::size_t>(p.front)], rb = r[static_cast<std::size_t>(p.back)];
  if (!valid(rf, max_range_m) || !valid(rb, max_range_m)) return std::nullopt;
  const SonarMount& mf = kP3dxSonarMounts[static_cast<std::size_t>(p.front)];
  const SonarMount& mb = kP3dxSonarMounts[static_cast<std::size_t>(p.back)];
  const double baseline_m = mf.x_m - mb.x_m;
  // Turned towards a wall on the left, the front disc is nearer; towards one on the right, farther.
  const double s = (side == WallSide::kLeft ? rb - rf : rf - rb) / baseline_m;
  if (std::abs(s) > 0.5) return std::nullopt;  // more than 30 deg: the discs cannot both see it side on
  const double alpha = std::asin(s);
  const auto n = side_normal(side, alpha);
  return SideWall{0.5 * (rf + along_normal(n, mf) + rb + along_normal(n, mb)), alpha};
}

std::optional<double> front_wall_m(const std::array<double, kSonarDiscs>& r, double alpha, double max_range_m) {
  const std::array<double, 2> n{std::cos(alpha), -std::sin(alpha)};  // the followed wall's direction
  double sum = 0.0;
  for (const int d : {3, 4}) {
    const double range = r[static_cast<std::size_t>(d)];
    if (!valid(range, max_range_m)) return std::nullopt;
    sum += range + along_normal(n, kP3dxSonarMounts[static_cast<std::size_t>(d)]);
  }
  return sum / 2.0;
}

std::optional<WallLine> fit_wall_line(const std::vector<WallSample>& samples, double normal0_rad) {
  if (samples.size() < 3) return std::nullopt;
  double phi = normal0_rad;
  WallLine line;
  for (int iteration = 0; iteration < 4; ++iteration) {
    // range_k + n0 . P_k = c - dphi * (n0' . P_k): a straight-line regression in (c, dphi).
    const double c0 = std::cos(phi), s0 = std::sin(phi);
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const WallSample& w : samples) {
      const double x = -s0 * w.x_m + c0 * w.y_m;
      const double y = w.range_m + c0 * w.x_m + s0 * w.y_m;
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
    const auto n = static_cast<double>(samples.size());
    const double var = sxx - sx * sx / n;
    const double dphi = var > 1e-9 ? -(sxy - sx * sy / n) / var : 0.0;
    line.spread_m = hi - lo;
    phi += std::clamp(dphi, -0.3, 0.3);
    if (std::abs(dphi) < 1e-7) break;
  }
  line.normal_rad = wrap(phi);
  const double c = std::cos(phi), s = std::sin(phi);
  double sq = 0;
  line.offset_m = 0;
  for (const WallSample& w : samples) line.offset_m += w.range_m + c * w.x_m + s * w.y_m;
  line.offset_m /= static_cast<double>(samples.size());
  for (const WallSample& w : samples) {
    const double e = w.range_m + c * w.x_m + s * w.y_m - line.offset_m;
    sq += e * e;
  }
  line.rms_m = std::sqrt(sq / static_cast<double>(samples.size()));
  return line;
}

WallSide wall_side_ahead(const std::array<double, kSonarDiscs>& r) {
  return std::min(r[1], r[2]) <= std::min(r[5], r[6]) ? WallSide::kLeft : WallSide::kRight;
}

CornerGeometry corner_geometry(const ArenaBox& a, double h, WallSide side) {
  CornerGeometry g;
  g.corner_x_m = std::cos(h) > 0.0 ? a.x_max : a.x_min;
  g.corner_y_m = std::sin(h) > 0.0 ? a.y_max : a.y_min;
  g.travel_rad = wrap(side == WallSide::kLeft ? h - kPi / 4.0 : h + kPi / 4.0);
  const double c = std::cos(g.travel_rad), s = std::sin(g.travel_rad);
  g.side_nx = side == WallSide::kLeft ? -s : s;
  g.side_ny = side == WallSide::kLeft ? c : -c;
  return g;
}

experiment::Pose pose_in_corner(const CornerGeometry& g, double side_m, double front_m, double alpha) {
  return {g.corner_x_m - front_m * std::cos(g.travel_rad) - side_m * g.side_nx,
          g.corner_y_m - front_m * std::sin(g.travel_rad) - side_m * g.side_ny, wrap(g.travel_rad + alpha)};
}

// --- the behaviour ---

WallPositionFix::WallPositionFix(ArcosClient& arcos, std::function<void(int)> wait_sips, ArenaBox arena,
                                 WallFixOptions options)
    : arcos_(&arcos), wait_sips_(std::move(wait_sips)), arena_(arena), options_(options) {}

void WallPositionFix::check_time(const char* phase) const {
  if (arcos_->state().robot_time_s - t0_ > options_.max_s)
    throw PositionFixError(std::string("position fix: ") + phase + " took longer than " +
                           std::to_string(static_cast<int>(options_.max_s)) + " s of robot time");
}

void WallPositionFix::sip() { wait_sips_(1); }

void WallPositionFix::halt() {
  arcos_->vel(0.0);
  arcos_->rvel(0.0);
  for (int i = 0; i < 30; ++i) {
    sip();
    const ArcosState& s = arcos_->state();
    if (!s.moving && std::abs(s.left_mps) < 1e-3 && std::abs(s.right_mps) < 1e-3) return;
  }
}

void WallPositionFix::turn_to(double heading_rad) {
  for (int round = 0; round < 4; ++round) {
    for (;;) {
      const double err = wrap(heading_rad - est().heading_rad);
      if (std::abs(err) < options_.heading_tolerance_rad) break;
      double rate = std::clamp(2.0 * err, -options_.turn_rps, options_.turn_rps);
      if (std::abs(rate) < 0.05) rate = std::copysign(0.05, err);
      arcos_->vel(0.0);
      arcos_->rvel(rate);
      sip();
      check_time("a turn");
    }
    halt();
    if (std::abs(wrap(heading_rad - est().heading_rad)) < 2.0 * options_.heading_tolerance_rad) return;
  }
}

void WallPositionFix::fresh(std::initializer_list<int> discs) {
  const std::uint64_t s0 = arcos_->state().sips;
  for (int i = 0; i < 40; ++i) {
    const ArcosState& s = arcos_->state();
    if (std::all_of(discs.begin(), discs.end(), [&](int d) { return s.sonar_sip[static_cast<std::size_t>(d)] > s0 + 1; }))
      return;
    sip();
  }
  throw PositionFixError("position fix: the sonars sent no readings (is SONAR enabled?)");
}

void WallPositionFix::approach() {
  const double h = options_.fix_heading_rad;
  turn_to(h);
  const experiment::Pose from = est();
  const double limit_m = std::hypot(arena_.x_max - arena_.x_min, arena_.y_max - arena_.y_min) + 0.5;
  const std::uint64_t s0 = arcos_->state().sips;
  for (;;) {
    const ArcosState& s = arcos_->state();
    double nearest = std::numeric_limits<double>::infinity();
    for (int d = 1; d <= 6; ++d)
      if (s.sonar_sip[static_cast<std::size_t>(d)] > s0 + 1) nearest = std::min(nearest, s.sonar_m[static_cast<std::size_t>(d)]);
    if (nearest <= options_.wall_stop_m || s.left_stalled || s.right_stalled) break;
    const experiment::Pose e = est();
    if (std::hypot(e.x_m - from.x_m, e.y_m - from.y_m) > limit_m)
      throw PositionFixError("position fix: no wall within the arena's diagonal at the fix heading");
    arcos_->vel(nearest < 1.5 ? options_.follow_mps : options_.travel_mps);
    arcos_->rvel(std::clamp(2.0 * wrap(h - e.heading_rad), -0.3, 0.3));
    sip();
    check_time("the drive to a wall");
  }
  halt();
}

SideWall WallPositionFix::align(WallSide side) {
  // Roughly parallel is enough to start following (the follow corrects by every fresh pair, and the corner
  // fix fits the wall's line); with noisy sonar a single pair's angle scatters by degrees.
  const Pair p = pair_of(side);
  SideWall last{};
  for (int round = 0; round < 5; ++round) {
    fresh({p.front, p.back});
    const auto w = side_wall(arcos_->state().sonar_m, side);
    if (!w) throw PositionFixError("position fix: the side sonars see no wall to follow");
    last = *w;
    if (std::abs(w->heading_rad) <= options_.follow_align_rad) return *w;
    turn_to(est().heading_rad - w->heading_rad);
  }
  return last;
}

void WallPositionFix::sample_side(WallSide side, std::uint64_t since_sip, const experiment::Pose& previous) {
  const ArcosState& s = arcos_->state();
  // A reading in this SIP was taken some time since the previous one: at the midpoint of the two poses, on
  // average (while steering the perpendicular position changes by millimetres per SIP).
  const experiment::Pose now = est();
  const experiment::Pose e{0.5 * (now.x_m + previous.x_m), 0.5 * (now.y_m + previous.y_m),
                           previous.heading_rad + 0.5 * wrap(now.heading_rad - previous.heading_rad)};
  const Pair p = pair_of(side);
  for (const int d : {p.front, p.back}) {
    const auto i = static_cast<std::size_t>(d);
    if (s.sonar_sip[i] != s.sips || s.sonar_sip[i] <= since_sip || !valid(s.sonar_m[i], 4.9)) continue;
    const SonarMount& m = kP3dxSonarMounts[i];
    const double c = std::cos(e.heading_rad), sn = std::sin(e.heading_rad);
    samples_.push_back({e.x_m + c * m.x_m - sn * m.y_m, e.y_m + sn * m.x_m + c * m.y_m, s.sonar_m[i]});
  }
}

std::optional<SideWall> WallPositionFix::measured_wall(WallSide side) {
  const experiment::Pose e = est();
  const double sign = side == WallSide::kLeft ? 1.0 : -1.0;
  const auto pair = side_wall(arcos_->state().sonar_m, side);
  // The normal points to the wall: +90 deg off the travel direction for a wall on the left, -90 on the right.
  const double normal0 = e.heading_rad - (pair ? pair->heading_rad : 0.0) + sign * kPi / 2.0;
  const auto line = fit_wall_line(samples_, normal0);
  baseline_m_ = line ? line->spread_m : 0.0;
  if (!line || line->spread_m < options_.min_fit_spread_m) {
    baseline_m_ = 0.226;
    return pair;
  }
  const double travel = line->normal_rad - sign * kPi / 2.0;
  const double distance = line->offset_m - (std::cos(line->normal_rad) * e.x_m + std::sin(line->normal_rad) * e.y_m);
  return SideWall{distance, wrap(e.heading_rad - travel)};
}

void WallPositionFix::follow(WallSide side) {
  const Pair p = pair_of(side);
  const double sign = side == WallSide::kLeft ? 1.0 : -1.0;  // too far from the wall: turn towards it
  SideWall wall = align(side);
  double parallel = est().heading_rad - wall.heading_rad;
  const double limit_m = std::max(arena_.x_max - arena_.x_min, arena_.y_max - arena_.y_min) + 0.5;
  const experiment::Pose from = est();
  const std::uint64_t s0 = arcos_->state().sips;
  // The latest front reading of each of #3, #4 and where the robot was when it came.
  struct Front {
    bool have = false;
    double range_m = 0.0, x_m = 0.0, y_m = 0.0;
  };
  std::array<Front, 2> front{};
  samples_.clear();
  experiment::Pose previous = est();
  for (;;) {
    const ArcosState& s = arcos_->state();
    const experiment::Pose e = est();
    sample_side(side, s0, previous);
    previous = e;
    const std::uint64_t sf = s.sonar_sip[static_cast<std::size_t>(p.front)], sb = s.sonar_sip[static_cast<std::size_t>(p.back)];
    if (sf > s0 && sb > s0 && std::max(sf, sb) == s.sips && (sf > sb ? sf - sb : sb - sf) <= 1) {
      if (const auto w = side_wall(s.sonar_m, side)) {
        wall = *w;
        parallel = e.heading_rad - w->heading_rad;
      }
    }
    double ahead_m = std::numeric_limits<double>::infinity();  // predicted centre distance to the wall ahead
    for (int i = 0; i < 2; ++i) {
      const auto d = static_cast<std::size_t>(3 + i);
      Front& f = front[static_cast<std::size_t>(i)];
      if (s.sonar_sip[d] == s.sips && s.sonar_sip[d] > s0) f = {true, s.sonar_m[d], e.x_m, e.y_m};
      if (f.have) {
        const double moved = (e.x_m - f.x_m) * std::cos(parallel) + (e.y_m - f.y_m) * std::sin(parallel);
        ahead_m = std::min(ahead_m, f.range_m + kP3dxSonarMounts[d].x_m - moved);
      }
    }
    if (ahead_m <= options_.corner_stop_m + 0.03 || s.left_stalled || s.right_stalled) break;
    if (std::hypot(e.x_m - from.x_m, e.y_m - from.y_m) > limit_m)
      throw PositionFixError("position fix: followed the wall farther than the arena is long without a corner");
    const double steer = std::clamp(1.0 * (wall.distance_m - options_.follow_distance_m), -0.26, 0.26);
    const double target = parallel + sign * steer;
    const double v = std::clamp(ahead_m - options_.corner_stop_m, 0.1, options_.follow_mps);
    arcos_->vel(v);
    arcos_->rvel(std::clamp(2.0 * wrap(target - e.heading_rad), -0.3, 0.3));
    sip();
    check_time("the wall following");
  }
  halt();
}

void WallPositionFix::drive_to(const experiment::Pose& target) {
  for (int leg = 0; leg < 3; ++leg) {
    experiment::Pose e = est();
    if (std::hypot(target.x_m - e.x_m, target.y_m - e.y_m) < options_.arrive_m) break;
    const double bearing = std::atan2(target.y_m - e.y_m, target.x_m - e.x_m);
    turn_to(bearing);
    for (;;) {
      e = est();
      const double dx = target.x_m - e.x_m, dy = target.y_m - e.y_m;
      const double along = dx * std::cos(bearing) + dy * std::sin(bearing);
      if (along <= 0.003) break;
      const double towards = std::hypot(dx, dy) > 0.2 ? std::atan2(dy, dx) : bearing;
      arcos_->vel(std::clamp(0.8 * along, 0.02, options_.travel_mps));
      arcos_->rvel(std::clamp(2.0 * wrap(towards - e.heading_rad), -0.3, 0.3));
      sip();
      check_time("the drive to the start");
    }
    halt();
  }
  turn_to(target.heading_rad);
}

WallFixResult WallPositionFix::fix(PoseEstimate& estimate) {
  estimate_ = &estimate;
  t0_ = arcos_->state().robot_time_s;
  WallFixResult r;
  approach();
  fresh({1, 2, 5, 6});
  r.side = wall_side_ahead(arcos_->state().sonar_m);
  const CornerGeometry g = corner_geometry(arena_, options_.fix_heading_rad, r.side);
  // Parallel to the wall by the estimate first (within the odometry's error), then by the sonars.
  turn_to(g.travel_rad);
  follow(r.side);
  const Pair p = pair_of(r.side);
  for (int round = 0;; ++round) {
    // A few sweeps at rest: the side pair joins the line fit, the two front discs are averaged.
    std::array<double, 2> front_sum{};
    for (int k = 0; k < options_.rest_sweeps; ++k) {
      const std::uint64_t before = arcos_->state().sips;
      fresh({p.front, p.back, 3, 4});
      for (const int d : {p.front, p.back}) {
        const auto i = static_cast<std::size_t>(d);
        if (arcos_->state().sonar_sip[i] <= before + 1 || !valid(arcos_->state().sonar_m[i], 4.9)) continue;
        const experiment::Pose e = est();
        const SonarMount& m = kP3dxSonarMounts[i];
        const double c = std::cos(e.heading_rad), sn = std::sin(e.heading_rad);
        samples_.push_back({e.x_m + c * m.x_m - sn * m.y_m, e.y_m + sn * m.x_m + c * m.y_m, arcos_->state().sonar_m[i]});
      }
      front_sum[0] += arcos_->state().sonar_m[3];
      front_sum[1] += arcos_->state().sonar_m[4];
    }
    const auto w = measured_wall(r.side);
    if (!w) throw PositionFixError("position fix: no wall beside the robot in the corner");
    if (std::abs(w->heading_rad) > options_.aligned_rad && round < 4) {
      turn_to(est().heading_rad - w->heading_rad);
      continue;
    }
    std::array<double, kSonarDiscs> mean = arcos_->state().sonar_m;
    mean[3] = front_sum[0] / options_.rest_sweeps;
    mean[4] = front_sum[1] / options_.rest_sweeps;
    const auto ahead = front_wall_m(mean, w->heading_rad);
    if (!ahead) throw PositionFixError("position fix: no wall ahead in the corner");
    r.before = est();
    r.fixed = pose_in_corner(g, w->distance_m, *ahead, w->heading_rad);
    r.wall_samples = static_cast<int>(samples_.size());
    r.wall_baseline_m = baseline_m_;
    estimate.reset(r.fixed, arcos_->state());
    break;
  }
  r.fix_robot_s = arcos_->state().robot_time_s - t0_;
  r.robot_s = r.fix_robot_s;
  return r;
}

WallFixResult WallPositionFix::run(PoseEstimate& estimate, const experiment::Pose& next_start) {
  WallFixResult r = fix(estimate);
  drive_to(next_start);
  r.robot_s = arcos_->state().robot_time_s - t0_;
  return r;
}

}  // namespace wmaze::robot
