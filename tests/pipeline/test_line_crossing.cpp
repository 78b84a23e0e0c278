// Lines across a branch (line_crossing.hpp, docs/method.md "Lines across a
// branch"): a short line that lies mostly within a branch's width of a
// longer line, in another direction, is dropped; one along it, a fork
// leaving it and a twig crossing it at another depth are kept. Shares are
// computed by hand on the 1 cm sample grid (both ends included).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "core/geometry.hpp"
#include "pipeline/line_crossing.hpp"

using namespace pushview;

namespace {

// A 40 cm branch along x at 1 m.
const Segment3D kMain{Eigen::Vector3d(-0.2, 0.0, 1.0), Eigen::Vector3d(0.2, 0.0, 1.0), false};

// A line of `length_m` through `mid` at `angle_deg` from x, in the plane z = mid.z.
Segment3D line_at(const Eigen::Vector3d& mid, double angle_deg, double length_m) {
  const double a = deg_to_rad(angle_deg);
  const Eigen::Vector3d d(std::cos(a), std::sin(a), 0.0);
  return {mid - 0.5 * length_m * d, mid + 0.5 * length_m * d, false};
}

}  // namespace

TEST_CASE("the share within the band counts the 1 cm samples by hand", "[line_crossing]") {
  LineCrossingConfig wide;
  wide.band_m = 0.025;  // no sample on the band's edge
  // Across the branch at its middle: samples at -5..5 cm, those within
  // 2.5 cm of its axis are -2..2: 5 of 11.
  CHECK(share_within_band(line_at({0, 0, 1}, 90, 0.10), kMain, wide) == Approx(5.0 / 11.0));
  const LineCrossingConfig cfg;  // band 2 cm
  // At 40 degrees the distance is |t| sin 40: within 2 cm for |t| <= 3.1 cm, 7 of 11.
  CHECK(share_within_band(line_at({0, 0, 1}, 40, 0.10), kMain, cfg) == Approx(7.0 / 11.0));
  // Along it, 1 cm off: every sample.
  CHECK(share_within_band(line_at({0, 0.01, 1}, 0, 0.10), kMain, cfg) == Approx(1.0));
  // The same crossing 5 cm in front: none.
  CHECK(share_within_band(line_at({0, 0, 0.95}, 40, 0.10), kMain, cfg) == Approx(0.0));
}

TEST_CASE("a short line across a longer one is dropped, in any input order", "[line_crossing]") {
  const LineCrossingConfig cfg;
  const Segment3D across = line_at({0.05, 0, 1}, 40, 0.10);
  const Segment3D elsewhere = line_at({0.0, 0.3, 1.2}, 70, 0.12);
  for (const std::vector<Segment3D>& in : {std::vector<Segment3D>{kMain, across, elsewhere},
                                           std::vector<Segment3D>{across, elsewhere, kMain}}) {
    const std::vector<Segment3D> out = drop_lines_across_branches(in, cfg);
    REQUIRE(out.size() == 2);
    // The kept lines keep their order; the longer is never the one dropped.
    const bool main_first = in.front().p0_m == kMain.p0_m;
    CHECK(out[main_first ? 0 : 1].p0_m == kMain.p0_m);
    CHECK(out[main_first ? 1 : 0].p0_m == elsewhere.p0_m);
  }
}

TEST_CASE("a line along the branch, a fork and a twig at another depth are kept", "[line_crossing]") {
  const LineCrossingConfig cfg;
  // Within min_angle_rad (15 degrees): the 3D duplicates' merge decides, not this rule.
  const Segment3D along = line_at({0.05, 0.005, 1}, 10, 0.10);
  // A fork: 20 cm leaving the axis at 45 degrees, within 2 cm for its first
  // 2.8 cm only (3 of 21 samples).
  const double a = deg_to_rad(45);
  const Segment3D fork{Eigen::Vector3d(0.1, 0, 1), Eigen::Vector3d(0.1 + 0.2 * std::cos(a), 0.2 * std::sin(a), 1), false};
  CHECK(share_within_band(fork, kMain, cfg) == Approx(3.0 / 21.0));
  // Across it at right angles (at most 5 of 11, under half), and across it 5 cm in front.
  const Segment3D perpendicular = line_at({-0.1, 0, 1}, 90, 0.10);
  const Segment3D in_front = line_at({0.0, 0, 0.95}, 40, 0.10);
  const std::vector<Segment3D> in{kMain, along, fork, perpendicular, in_front};
  CHECK(drop_lines_across_branches(in, cfg).size() == in.size());
}

TEST_CASE("line_crossing.enabled = false keeps every line", "[line_crossing]") {
  LineCrossingConfig cfg;
  cfg.enabled = false;
  const std::vector<Segment3D> in{kMain, line_at({0.05, 0, 1}, 40, 0.10)};
  CHECK(drop_lines_across_branches(in, cfg).size() == 2);
  cfg.enabled = true;
  CHECK(drop_lines_across_branches(in, cfg).size() == 1);
}

TEST_CASE("which lines are kept does not depend on the frame they are given in", "[line_crossing]") {
  // A rigid motion keeps lengths, distances and angles, so the same lines go.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Segment3D> lines{kMain};
  for (int i = 0; i < 30; ++i)
    lines.push_back(line_at({0.2 * u(rng), 0.03 * u(rng), 1.0 + 0.02 * u(rng)}, 90 * u(rng), 0.05 + 0.1 * std::abs(u(rng))));
  const LineCrossingConfig cfg;
  const std::vector<Segment3D> ref = drop_lines_across_branches(lines, cfg);
  REQUIRE(ref.size() < lines.size());  // some of them cross the branch
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Quaterniond q = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d t(u(rng), u(rng), 2.0 + u(rng));
    std::vector<Segment3D> moved;
    for (const Segment3D& s : lines) moved.push_back({q * s.p0_m + t, q * s.p1_m + t, false});
    const std::vector<Segment3D> out = drop_lines_across_branches(moved, cfg);
    REQUIRE(out.size() == ref.size());
    for (size_t i = 0; i < out.size(); ++i) CHECK((q.inverse() * (out[i].p0_m - t) - ref[i].p0_m).norm() < 1e-9);
  }
}

TEST_CASE("a sample step of zero, or far under a millimetre, still samples the line", "[line_crossing]") {
  // A config may set any number; a zero step is the default 1 cm and a step
  // under 1 mm samples at 1 mm, so the share stays the same and finite.
  const Segment3D across = line_at({0, 0, 1}, 40, 0.10);
  LineCrossingConfig cfg;
  const double ref = share_within_band(across, kMain, cfg);
  cfg.sample_step_m = 0;
  CHECK(share_within_band(across, kMain, cfg) == Approx(ref));
  cfg.sample_step_m = 1e-12;
  const double fine = share_within_band(across, kMain, cfg);
  CHECK(fine == Approx(2 * 0.02 / std::sin(deg_to_rad(40)) / 0.10).margin(0.02));  // the band's true share
}

TEST_CASE("a dropped line is reported with the line it crosses", "[line_crossing][explain]") {
  const LineCrossingConfig cfg;
  const Segment3D across = line_at({0.05, 0, 1}, 40, 0.10);
  std::vector<DroppedLine> dropped;
  const std::vector<Segment3D> out = drop_lines_across_branches({across, kMain}, cfg, &dropped);
  REQUIRE(out.size() == 1);
  REQUIRE(dropped.size() == 1);
  CHECK(dropped[0].check == DroppedLine::Check::Crossing);
  CHECK(dropped[0].line.p0_m == across.p0_m);
  CHECK(dropped[0].crossed.p0_m == kMain.p0_m);
  CHECK(dropped[0].angle_deg == Approx(40).margin(1e-6));
  CHECK(dropped[0].share == Approx(7.0 / 11.0));
  // Nothing dropped, nothing reported.
  dropped.clear();
  drop_lines_across_branches({kMain, line_at({0, 0, 0.95}, 40, 0.10)}, cfg, &dropped);
  CHECK(dropped.empty());
}
