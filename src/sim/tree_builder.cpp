// Procedural orchard tree (see tree_builder.hpp). Sizes follow real orchards
// seen from 0.4-1.5 m by an RGB-D camera: fruit 6-8 cm, branches 5-15 mm in
// radius (limbs up to 20 mm), leaves 5-11 cm, foliage of the next row 2-6 m
// away. Branches are chains of straight segments, each hanging on the one
// before it, side twigs hang on the segment they grow from, every leaf and
// fruit on the segment nearest its stem, so that a push moves what it should.
#include "sim/tree_builder.hpp"
#include "core/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/fruit_type.hpp"
#include "sim/lighting.hpp"
#include "sim/rng.hpp"

namespace pushview::sim {
namespace {
using V = Eigen::Vector3d;
double seg_point_dist(const V& a, const V& b, const V& p, V* closest = nullptr) {
  const V q = closest_point_on_segment<3>(p, a, b);
  if (closest) *closest = q;
  return (p - q).norm();
}

V any_perp(const V& d) {
  V a = std::abs(d.x()) < 0.9 ? V::UnitX() : V::UnitY();
  return d.cross(a).normalized();
}

struct Builder {
  const SynthParams& P;
  std::string variety;  // resolved: never "auto"
  Rng rng;
  SceneModel m;
  V c = V::Zero();  // target centre
  double rf = 0.038;  // target mean radius
  double R_px = 40;   // target image radius
  Eigen::Vector2d c_px;

  Builder(const SynthParams& p, uint64_t s) : P(p), rng(s) {}

  V bark() {
    const double g = rng.uniform(0.85, 1.15);
    const bool grey = rng.chance(0.35);
    V b = grey ? V(0.46, 0.43, 0.38) : V(0.44, 0.35, 0.27);
    return (b * g + V(rng.normal(0, 0.015), rng.normal(0, 0.015), rng.normal(0, 0.015))).cwiseMax(0.05);
  }

  // Nearest approach of a segment (with radius r) to any fruit surface > margin.
  bool clear_of_fruits(const V& a, const V& b, double r, double margin = 0.004) const {
    for (const auto& f : m.fruits)
      if (seg_point_dist(a, b, f.center) < f.radii.maxCoeff() + r + margin) return false;
    for (const auto& d : m.decoys)
      if (seg_point_dist(a, b, d.center) < d.radius + r + margin) return false;
    return true;
  }
  // Whether a segment would be drawn over the target's disc and lie in front of it.
  bool over_target(const V& a, const V& b, double r) const {
    for (int k = 0; k <= 8; ++k) {
      const V p = a + (b - a) * (k / 8.0);
      if (p.z() < 0.05 || p.z() > c.z()) continue;
      const Eigen::Vector2d q = project_px(m.camera, p);
      if ((q - c_px).norm() < R_px + r * m.camera.fx / p.z() + 4) return true;
    }
    return false;
  }

  int add_seg(int parent, const V& p0, const V& p1, double r, const V& rgb, double v0) {
    BranchSeg s;
    s.id = int(m.branches.size()) + 1;
    s.parent = parent;
    s.p0 = p0;
    s.p1 = p1;
    s.radius = r;
    s.bark_rgb = rgb;
    s.tex_v0 = v0;
    m.branches.push_back(s);
    return int(m.branches.size()) - 1;
  }

  // Points of a gently curved polyline through `through` (t = 0) along d,
  // bent by kappa (1/m) towards n, from t0 < 0 to t1 > 0 in nseg pieces.
  static std::vector<V> curve(const V& through, const V& d, const V& n, double kappa,
                              double t0, double t1, int nseg) {
    std::vector<V> pts;
    for (int k = 0; k <= nseg; ++k) {
      const double t = t0 + (t1 - t0) * k / nseg;
      pts.push_back(through + d * t + n * (0.5 * kappa * t * t));
    }
    return pts;
  }

  // Adds a chain of segments along pts (base first). Returns segment indices;
  // empty when `check` is set and a segment would touch a fruit.
  std::vector<int> add_chain(int parent, const std::vector<V>& pts, double r0, double r1,
                             bool check_fruits, bool avoid_target_front) {
    const int n = int(pts.size()) - 1;
    std::vector<double> radii;
    for (int k = 0; k < n; ++k) radii.push_back(std::max(0.003, r0 + (r1 - r0) * k / std::max(1, n - 1)));
    for (int k = 0; k < n; ++k) {
      if (check_fruits && !clear_of_fruits(pts[k], pts[k + 1], radii[k])) return {};
      if (avoid_target_front && over_target(pts[k], pts[k + 1], radii[k])) return {};
    }
    const V rgb = bark();
    std::vector<int> ids;
    double v = rng.uniform(0, 10);
    int par = parent;
    for (int k = 0; k < n; ++k) {
      const V shade = rgb * rng.uniform(0.93, 1.07);
      par = add_seg(par, pts[k], pts[k + 1], radii[k], shade, v);
      v += (pts[k + 1] - pts[k]).norm();
      ids.push_back(par);
    }
    return ids;
  }

  V leaf_rgb() {
    static const V citrus[] = {{0.11, 0.25, 0.07}, {0.14, 0.3, 0.08}, {0.09, 0.21, 0.06}, {0.18, 0.34, 0.1}};
    static const V apple[] = {{0.2, 0.36, 0.11}, {0.16, 0.31, 0.09}, {0.25, 0.42, 0.14}, {0.13, 0.27, 0.08}};
    const V* pal = P.fruit == "apple" ? apple : citrus;
    V g = pal[rng.integer(0, 3)] * rng.uniform(0.8, 1.2);
    if (rng.chance(0.06)) g = V(0.36, 0.42, 0.14) * rng.uniform(0.85, 1.1);  // old / yellowing
    g += V(rng.normal(0, 0.012), rng.normal(0, 0.015), rng.normal(0, 0.01));
    return g.cwiseMax(0.03);
  }

  bool leaf_ok(const Leaf& l, bool allow_front) const {
    const V mid = l.base + l.axis * (0.5 * l.length), tip = l.base + l.axis * l.length;
    for (const auto& f : m.fruits) {
      const double rr = f.radii.maxCoeff() + 0.006;
      if ((mid - f.center).norm() < rr + 0.5 * l.width || (tip - f.center).norm() < rr ||
          (l.base - f.center).norm() < rr)
        return false;
    }
    if (mid.z() < 0.12) return false;
    if (!allow_front && mid.z() < c.z()) {
      const double reach = 0.55 * l.length * m.camera.fx / mid.z();
      if ((project_px(m.camera, mid) - c_px).norm() < R_px + reach) return false;
    }
    return true;
  }

  Leaf make_leaf(int parent, const V& base, const V& axis_hint) {
    Leaf l;
    l.parent = parent;
    l.base = base;
    const bool citrus = P.fruit != "apple";
    l.length = rng.uniform(0.055, 0.1) * (citrus ? 1.05 : 1.0);
    l.width = l.length * rng.uniform(citrus ? 0.36 : 0.42, citrus ? 0.5 : 0.58);
    l.axis = (axis_hint.normalized() + V(rng.normal(0, 0.35), rng.normal(0, 0.35), rng.normal(0, 0.35))).normalized();
    V n = V(rng.normal(0, 0.6), -1.0 + rng.normal(0, 0.4), -0.6 + rng.normal(0, 0.6));
    n = (n - n.dot(l.axis) * l.axis);
    if (n.norm() < 1e-6) n = any_perp(l.axis);
    l.normal = n.normalized();
    l.fold = rng.uniform(0.05, 0.45);
    l.curl = rng.uniform(-0.3, 0.6);
    l.rgb = leaf_rgb();
    return l;
  }

  // Leaf clusters along a segment: nodes every few cm, 1-3 leaves per node,
  // pointing outwards and towards the tip, plus a rosette at the free end.
  void leaves_on(int seg, double density, bool tip_rosette) {
    const BranchSeg s = m.branches[seg];
    const V d = (s.p1 - s.p0);
    const double L = d.norm();
    if (L < 1e-6) return;
    const V u = d / L;
    for (double t = rng.uniform(0.02, 0.06); t < L; t += rng.uniform(0.035, 0.07) / density) {
      const int k = rng.integer(1, 3);
      for (int i = 0; i < k; ++i) {
        const double a = rng.uniform(0, 2 * kPi);
        const V e1 = any_perp(u), e2 = u.cross(e1);
        const V out = std::cos(a) * e1 + std::sin(a) * e2;
        const V base = s.p0 + u * t + out * s.radius;
        Leaf l = make_leaf(seg, base, out + u * rng.uniform(0.3, 1.0));
        if (leaf_ok(l, rng.chance(0.1))) m.leaves.push_back(l);
      }
    }
    if (tip_rosette) {
      const int k = rng.integer(3, 6);
      for (int i = 0; i < k; ++i) {
        const double a = 2 * kPi * i / k + rng.uniform(-0.3, 0.3);
        const V e1 = any_perp(u), e2 = u.cross(e1);
        const V out = std::cos(a) * e1 + std::sin(a) * e2;
        Leaf l = make_leaf(seg, s.p1, out * 0.8 + u * rng.uniform(0.4, 1.0));
        if (leaf_ok(l, rng.chance(0.1))) m.leaves.push_back(l);
      }
    }
  }

  V random_dir_in_image(double tz_sd) {
    const double th = rng.uniform(0, kPi);
    return V(std::cos(th), std::sin(th), rng.normal(0, tz_sd)).normalized();
  }

  Fruit make_fruit(bool target, const V& center) {
    Fruit f;
    f.type = P.fruit;
    f.target = target;
    f.center = center;
    f.tex_seed = rng.seed32();
    const double tilt = rng.normal(0, 0.25), spin = rng.uniform(0, 2 * kPi);
    Eigen::Matrix3d R = (Eigen::AngleAxisd(tilt, V::UnitZ()) *
                         Eigen::AngleAxisd(rng.normal(0, 0.25), V::UnitX()) *
                         Eigen::AngleAxisd(spin, V::UnitY())).toRotationMatrix();
    if (P.fruit == "apple") {
      const double r = rng.uniform(0.034, 0.041);
      f.radii = V(r, r * rng.uniform(0.86, 0.95), r);
      // rgb: the over-colour, rgb2: the ground colour showing through (textures.cpp)
      if (variety == "red") {
        f.rgb = V(0.62, 0.07, 0.06) * rng.uniform(0.8, 1.1);
        f.rgb2 = V(0.55, 0.12, 0.07) * rng.uniform(0.9, 1.05);
      } else if (variety == "bicolour") {
        f.rgb = V(0.62, 0.07, 0.06) * rng.uniform(0.8, 1.1);
        f.rgb2 = V(0.62, 0.55, 0.2) * rng.uniform(0.85, 1.05);
      } else if (variety == "green") {  // Granny-Smith-like: green, a paler flank
        f.rgb = V(0.34, 0.56, 0.15) * rng.uniform(0.88, 1.08);
        f.rgb2 = V(0.46, 0.62, 0.2) * rng.uniform(0.9, 1.05);
      } else {  // yellow, Golden-like: yellow-green, sometimes a faint orange blush
        f.rgb = V(0.78, 0.72, 0.26) * rng.uniform(0.88, 1.06);
        f.rgb2 = rng.chance(0.4) ? V(0.8, 0.56, 0.22) : V(0.68, 0.7, 0.28) * rng.uniform(0.9, 1.05);
      }
    } else if (P.fruit == "lemon") {
      const double r = rng.uniform(0.028, 0.032);
      f.radii = V(r, r * rng.uniform(1.25, 1.42), r * rng.uniform(0.95, 1.0));
      R = (Eigen::AngleAxisd(rng.normal(0, 0.45), V::UnitZ()) *
           Eigen::AngleAxisd(rng.normal(0, 0.35), V::UnitX())).toRotationMatrix();
      if (variety == "unripe") {  // green-yellow
        f.rgb = V(0.56, 0.66, 0.16) * rng.uniform(0.88, 1.05);
        f.rgb2 = V(0.42, 0.58, 0.12) * rng.uniform(0.9, 1.05);
      } else {
        f.rgb = V(0.93, 0.8, 0.16) * rng.uniform(0.9, 1.05);
        f.rgb2 = rng.chance(0.3) ? V(0.6, 0.68, 0.18) : V(0.88, 0.78, 0.22);
      }
    } else {
      const double r = rng.uniform(0.035, 0.041);
      f.radii = V(r, r * rng.uniform(0.95, 1.0), r);
      if (variety == "unripe") {  // green turning yellow-orange
        f.rgb = V(0.64, 0.6, 0.12) * rng.uniform(0.88, 1.05);
        f.rgb2 = V(0.4, 0.55, 0.1) * rng.uniform(0.9, 1.05);
      } else {
        f.rgb = V(0.93, 0.46, 0.05) * rng.uniform(0.9, 1.05);
        f.rgb2 = rng.chance(0.15) ? V(0.62, 0.52, 0.1) : V(0.85, 0.36, 0.03);
      }
    }
    f.rotation = R;
    const V up = -R.col(1);  // the stem end of the fruit's axis (y is down)
    const V top = center + up * f.radii.y();
    f.stem_top = top + V(rng.normal(0, 0.004), -rng.uniform(0.012, 0.025), rng.normal(0, 0.004));
    return f;
  }

  int nearest_branch(const V& p, double* dist = nullptr, V* at = nullptr) const {
    int best = -1;
    double bd = 1e9;
    for (size_t i = 0; i < m.branches.size(); ++i) {
      V q;
      const double d = seg_point_dist(m.branches[i].p0, m.branches[i].p1, p, &q) - m.branches[i].radius;
      if (d < bd) bd = d, best = int(i), at ? (void)(*at = q) : (void)0;
    }
    if (dist) *dist = bd;
    return best;
  }
};

double cover_S(double y) { y = std::clamp(y, -1.0, 1.0); return y * std::sqrt(1 - y * y) + std::asin(y) + kPi / 2; }

}  // namespace

double disc_band_cover(double o, double w) {
  return (cover_S(o + w) - cover_S(o - w)) / kPi;
}

Band level_band(const std::string& level) {
  if (level == "high") return {0.70, 0.95};
  if (level == "mid") return {0.45, 0.70};
  if (level == "low") return {0.20, 0.45};
  throw std::invalid_argument("unknown level '" + level + "' (expected high, mid or low)");
}

const std::vector<std::string>& fruit_varieties(const std::string& fruit) {
  static const std::vector<std::string> apple{"red", "bicolour", "green", "yellow"}, citrus{"ripe", "unripe"};
  if (fruit == "apple") return apple;
  if (fruit == "lemon" || fruit == "orange") return citrus;
  throw std::invalid_argument("unknown fruit '" + fruit + "' (expected apple, lemon or orange)");
}

void validate_params(const SynthParams& p) {
  const auto& vs = fruit_varieties(p.fruit);
  level_band(p.level);
  lighting_preset(p.lighting);
  if (p.variety != "auto" && std::find(vs.begin(), vs.end(), p.variety) == vs.end()) {
    std::string all;
    for (const auto& v : vs) all += (all.empty() ? "" : ", ") + v;
    throw std::invalid_argument("unknown variety '" + p.variety + "' for " + p.fruit + " (expected auto, " + all + ")");
  }
  if (p.cluster != -1 && (p.cluster < 1 || p.cluster > 5))
    throw std::invalid_argument("cluster must be 1-5 fruits (or -1: drawn), got " + std::to_string(p.cluster));
  if (p.decoys < -1 || p.decoys > 3)
    throw std::invalid_argument("decoys must be 0-3 (or -1: drawn), got " + std::to_string(p.decoys));
  if (!(p.min_z_m >= 0.3 && p.max_z_m >= p.min_z_m && p.max_z_m <= 3.0))
    throw std::invalid_argument("target depth range must lie in 0.3-3 m with min <= max");
  if (!(std::abs(p.exposure_ev) <= 4.0))
    throw std::invalid_argument("exposure must be within +-4 EV");
  if (!(p.cast.minCoeff() > 0.0 && p.cast.maxCoeff() <= 4.0))
    throw std::invalid_argument("colour cast gains must be in (0, 4]");
  if (p.sensor != "d435" && p.sensor != "azure_kinect")
    throw std::invalid_argument("unknown sensor '" + p.sensor + "' (expected d435 or azure_kinect)");
  if (!(p.depth_fatten_px >= 0.0 && p.depth_fatten_px <= 10.0))
    throw std::invalid_argument("depth fattening must be 0-10 px");
  if (!(p.depth_mixed_share >= 0.0 && p.depth_mixed_share <= 1.0))
    throw std::invalid_argument("mixed-pixel share must be 0-1");
  if (p.dark_holes != "daylight" && p.dark_holes != "sensor")
    throw std::invalid_argument("unknown dark holes '" + p.dark_holes + "' (expected daylight or sensor)");
}

namespace {

// Step 1: the target fruit and the camera, from the seed only (the same in
// every attempt, so that retries change the tree around the same fruit).
void place_target(Builder& b, const SynthParams& p, int attempt) {
  const Intrinsics& K = p.camera;
  b.m.camera = K;
  b.m.lighting = p.lighting;
  b.m.fruit_type = p.fruit;
  b.m.level = p.level;
  b.m.seed = p.seed;
  b.m.attempt = attempt;
  const double u = b.rng.uniform(0.32, 0.68) * K.width, v = b.rng.uniform(0.32, 0.68) * K.height;
  const double z = b.rng.uniform(p.min_z_m, p.max_z_m);
  b.c = backproject(K, u, v, z);
  Fruit t = b.make_fruit(true, b.c);
  t.id = 1;
  b.m.fruits.push_back(t);
  b.rf = (t.radii.x() + t.radii.y()) / 2;
  b.c_px = Eigen::Vector2d(u, v);
  b.R_px = b.rf * K.fx / z;
}

// Step 2: the per-attempt sensor, bark and sun draws.
void draw_scene_constants(Builder& b, const SynthParams& p) {
  Rng& r = b.rng;
  b.m.sensor_seed = r.seed32();
  b.m.bark_seed = r.seed32();
  b.m.exposure_jitter = r.uniform(0.9, 1.1);
  const V s = lighting_preset(p.lighting).sun_dir.normalized();
  b.m.sun_dir = (s + V(r.normal(0, 0.12), r.normal(0, 0.08), r.normal(0, 0.12))).normalized();
}

// Step 3a: the target's cluster: n - 1 fruits touching the target or one
// another, beside and below it (they hang from the same spur), never far in
// front of it.
void add_cluster_neighbours(Builder& b, int n) {
  Rng& r = b.rng;
  const double tz = b.m.fruits[0].center.z();
  int placed = 1;
  for (int tries = 0; placed < n && tries < 80; ++tries) {
    const Fruit anchor = b.m.fruits[size_t(r.integer(0, placed - 1))];
    const double a = r.uniform(-0.35, kPi + 0.35);  // image y is down: mostly beside and below
    const V dir = V(std::cos(a), std::sin(a), r.normal(0, 0.35)).normalized();
    Fruit f = b.make_fruit(false, anchor.center);
    const double ra = anchor.radii.mean(), rn = f.radii.mean();
    const V shift = dir * (ra + rn) * r.uniform(0.97, 1.02);
    f.center += shift;
    f.stem_top += shift;
    bool ok = f.center.z() > tz - 0.5 * b.rf && f.center.z() > 0.3;
    for (const auto& o : b.m.fruits)
      if ((o.center - f.center).norm() < 0.93 * (o.radii.mean() + rn)) ok = false;
    if (!ok) continue;
    f.id = int(b.m.fruits.size()) + 1;
    b.m.fruits.push_back(f);
    ++placed;
  }
  b.m.cluster = placed;
}

// Step 3c: decoys, round things of fruit colour that are not fruit (a ball,
// a reference sphere), beside the fruits and never in front of the target.
void add_decoys(Builder& b, int n) {
  static const V palette[] = {{0.7, 0.06, 0.05}, {0.95, 0.42, 0.04}, {0.92, 0.82, 0.12}, {0.4, 0.62, 0.12}};
  Rng& r = b.rng;
  const Intrinsics& K = b.m.camera;
  for (int placed = 0, tries = 0; placed < n && tries < 40; ++tries) {
    Decoy d;
    d.radius = r.uniform(0.032, 0.046);
    const double u = r.uniform(0.1, 0.9) * K.width, v = r.uniform(0.1, 0.9) * K.height;
    const double z = std::max(0.35, b.c.z() + r.uniform(-0.15, 0.4));
    d.center = backproject(K, u, v, z);
    d.rgb = (r.chance(0.4) ? b.m.fruits[0].rgb : palette[r.integer(0, 3)]) * r.uniform(0.9, 1.1);
    d.shine = r.uniform(0.4, 0.9);
    bool ok = true;
    for (const auto& o : b.m.fruits)
      if ((o.center - d.center).norm() < o.radii.maxCoeff() + d.radius + 0.01) ok = false;
    for (const auto& o : b.m.decoys)
      if ((o.center - d.center).norm() < o.radius + d.radius + 0.01) ok = false;
    if (ok && z < b.c.z() + d.radius) {
      const double rp = d.radius * K.fx / z;
      if ((Eigen::Vector2d(u, v) - b.c_px).norm() < b.R_px + rp + 0.01 * K.fx / z) ok = false;
    }
    if (!ok) continue;
    b.m.decoys.push_back(d);
    ++placed;
  }
}

// Step 3: distractor fruits (same crop), placed before the branches so that
// the branches keep clear of them; never in front of the target's disc.
void add_distractor_fruits(Builder& b) {
  Rng& r = b.rng;
  const Intrinsics& K = b.m.camera;
  const V c = b.c;
  const int ndis = r.integer(0, 3);
  for (int i = 0, tries = 0; i < ndis && tries < 40; ++tries) {
    const double u = r.uniform(0.08, 0.92) * K.width, v = r.uniform(0.08, 0.92) * K.height;
    const double z = std::max(0.38, c.z() + r.uniform(-0.12, 0.3));
    const V ctr = backproject(K, u, v, z);
    Fruit f = b.make_fruit(false, ctr);
    bool ok = true;
    for (const auto& o : b.m.fruits)
      if ((o.center - ctr).norm() < o.radii.maxCoeff() + f.radii.maxCoeff() + 0.01) ok = false;
    if (ok && z < c.z()) {
      const double rp = f.radii.maxCoeff() * K.fx / z;
      if ((Eigen::Vector2d(u, v) - b.c_px).norm() < b.R_px + rp + 6) ok = false;
    }
    if (!ok) continue;
    f.id = int(b.m.fruits.size()) + 1;
    b.m.fruits.push_back(f);
    ++i;
  }
}

// Step 4: one or two scaffold limbs behind the fruit, across the view.
// Returns their segment indices.
std::vector<int> add_scaffold_limbs(Builder& b) {
  Rng& r = b.rng;
  const Intrinsics& K = b.m.camera;
  const int nlimb = r.integer(1, 2);
  std::vector<int> limb_segs;
  for (int i = 0, tries = 0; i < nlimb && tries < 20; ++tries) {
    const double zl = b.c.z() + r.uniform(0.1, 0.35);
    const V through = backproject(K, r.uniform(0.1, 0.9) * K.width, r.uniform(0.1, 0.9) * K.height, zl);
    const V d = b.random_dir_in_image(0.25);
    const V n = any_perp(d);
    const double span = zl * 1.6;
    auto pts = Builder::curve(through, d, n, r.uniform(-0.8, 0.8), -span * r.uniform(0.5, 0.8),
                              span * r.uniform(0.4, 0.7), r.integer(4, 6));
    auto ids = b.add_chain(-1, pts, r.uniform(0.013, 0.02), r.uniform(0.009, 0.013), true, true);
    if (ids.empty()) continue;
    limb_segs.insert(limb_segs.end(), ids.begin(), ids.end());
    ++i;
  }
  return limb_segs;
}

// Step 5: the bearing branch through the target's stem top, with its leaves;
// the target hangs on its nearest segment.
void add_bearing_branch(Builder& b) {
  Rng& r = b.rng;
  Fruit& tgt = b.m.fruits[0];
  int bearing_seg = -1;
  for (int tries = 0; tries < 30 && bearing_seg < 0; ++tries) {
    const double th = r.uniform(-0.6, 0.6) + (r.chance(0.5) ? kPi : 0);
    const V d = V(std::cos(th), std::sin(th) * 0.7, r.normal(0, 0.35)).normalized();
    V n = V(0, -1, 0);
    n = (n - n.dot(d) * d).normalized();
    const double rb = r.uniform(0.005, 0.008);
    auto pts = Builder::curve(tgt.stem_top + V(0, -rb, 0), d, n, r.uniform(0.0, 1.5),
                              -r.uniform(0.25, 0.45), r.uniform(0.08, 0.25), r.integer(3, 5));
    auto ids = b.add_chain(-1, pts, rb * 1.4, rb * 0.8, true, true);
    if (ids.empty()) continue;
    double dist;
    bearing_seg = b.nearest_branch(tgt.stem_top, &dist);
    tgt.parent = bearing_seg;
    for (int id : ids) b.leaves_on(id, 1.1, id == ids.back());
  }
}

// Step 6: side twigs from the limbs, carrying most of the foliage.
void add_side_twigs(Builder& b, const std::vector<int>& limb_segs) {
  Rng& r = b.rng;
  for (int seg : limb_segs) {
    const int k = r.integer(1, 3);
    for (int i = 0; i < k; ++i) {
      const BranchSeg s = b.m.branches[seg];
      const V at = s.p0 + (s.p1 - s.p0) * r.uniform(0.1, 0.9);
      V d = any_perp((s.p1 - s.p0).normalized());
      d = (d * std::cos(r.uniform(0, 2 * kPi)) + (s.p1 - s.p0).normalized() * 0.7 +
           V(0, 0, -r.uniform(0.0, 0.6))).normalized();
      auto pts = Builder::curve(at, d, any_perp(d), r.uniform(-2, 2), 0.0, r.uniform(0.12, 0.35), r.integer(2, 3));
      auto ids = b.add_chain(seg, pts, r.uniform(0.005, 0.008), r.uniform(0.004, 0.005), true, true);
      for (int id : ids) b.leaves_on(id, 1.0, id == ids.back());
    }
    b.leaves_on(seg, 0.6, false);
  }
}

// Offset (in target radii) of a band of half width w whose cover of the
// target's disc is `want` (cover falls with |offset|): bisection.
double band_offset_for_cover(double want, double w) {
  double lo = 0, hi = 1 + w;
  if (disc_band_cover(0, w) < want) hi = 0;
  for (int it = 0; it < 40; ++it) {
    const double mid = (lo + hi) / 2;
    (disc_band_cover(mid, w) > want ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

// Step 7: front branches across the target, offset so that together they
// hide about `branch_cover` of it. Returns their segment indices.
std::vector<int> add_front_branches(Builder& b, const std::vector<int>& limb_segs, double branch_cover) {
  Rng& r = b.rng;
  const Intrinsics& K = b.m.camera;
  const Fruit& tgt = b.m.fruits[0];
  const V c = b.c;
  const int nfront = branch_cover > 0.42 ? 2 : 1;
  std::vector<int> front_segs;
  for (int i = 0; i < nfront; ++i) {
    const double want = branch_cover / nfront;
    for (int tries = 0; tries < 25; ++tries) {
      const double zo = std::max(0.31, c.z() - tgt.radii.maxCoeff() - r.uniform(0.03, 0.22));
      const double rb = r.uniform(0.005, 0.012);
      const double w = (rb / zo) / (b.rf / c.z());  // half width in target radii
      const double off = band_offset_for_cover(want, w) * (r.chance(0.5) ? 1 : -1);
      const double th = r.uniform(0, kPi);
      const Eigen::Vector2d dir2(std::cos(th), std::sin(th)), nrm2(-dir2.y(), dir2.x());
      const Eigen::Vector2d cpx = b.c_px + nrm2 * off * b.R_px;
      const V C = backproject(K, cpx.x(), cpx.y(), zo);
      // 3D direction whose projection at C runs along dir2.
      const V d = (V(dir2.x() / K.fx, dir2.y() / K.fy, 0).normalized() + V(0, 0, r.normal(0, 0.08))).normalized();
      const V n = d.cross(V::UnitZ()).normalized();
      const double t0 = -r.uniform(0.2, 0.5), t1 = r.uniform(0.1, 0.3);
      auto pts = Builder::curve(C, d, n, r.uniform(-0.6, 0.6), t0, t1, r.integer(3, 5));
      if (r.chance(0.5)) std::reverse(pts.begin(), pts.end());
      // The base may hang on a limb: start there when one is near the base end.
      int parent = -1;
      if (!limb_segs.empty() && r.chance(0.6)) {
        double dist;
        V at = V::Zero();
        const int near = b.nearest_branch(pts.front(), &dist, &at);
        if (near >= 0 && dist < 0.25) {
          pts.insert(pts.begin(), at);
          parent = near;
        }
      }
      auto ids = b.add_chain(parent, pts, rb * 1.25, rb * 0.8, true, false);
      if (ids.empty()) continue;
      front_segs.insert(front_segs.end(), ids.begin(), ids.end());
      for (int id : ids) b.leaves_on(id, 0.8, id == ids.back());
      break;
    }
  }
  return front_segs;
}

// Step 8: front leaves over the target hiding about `leaf_cover` of it, on
// short twigs from the nearest front branch (or floating in front, their
// twig hidden).
void add_front_leaves(Builder& b, const std::vector<int>& front_segs, double leaf_cover) {
  Rng& r = b.rng;
  const Intrinsics& K = b.m.camera;
  const Fruit& tgt = b.m.fruits[0];
  const V c = b.c;
  for (int tries = 0; leaf_cover > 0.03 && tries < 30; ++tries) {
    const double zl = std::max(0.32, c.z() - tgt.radii.maxCoeff() - r.uniform(0.02, 0.15));
    const double a = r.uniform(0, 2 * kPi), rho = r.uniform(0.4, 1.2) * b.R_px;
    const Eigen::Vector2d q = b.c_px + rho * Eigen::Vector2d(std::cos(a), std::sin(a));
    const V mid = backproject(K, q.x(), q.y(), zl);
    double dist;
    V at = V::Zero();
    int parent = front_segs.empty() ? b.nearest_branch(mid, &dist, &at) : -1;
    if (!front_segs.empty()) {
      double best = 1e9;
      for (int s : front_segs) {
        V qq;
        const double dd = seg_point_dist(b.m.branches[s].p0, b.m.branches[s].p1, mid, &qq);
        if (dd < best) best = dd, parent = s, at = qq;
      }
    }
    const V axis_hint = (mid - at).norm() > 1e-4 ? V(mid - at) : V(1, 0, 0);
    Leaf l = b.make_leaf(parent, mid, axis_hint);
    l.base = mid - l.axis * (0.5 * l.length);
    if (!b.leaf_ok(l, true)) continue;
    b.m.leaves.push_back(l);
    const double area_px = 0.62 * l.length * l.width * std::abs(l.normal.z()) * (K.fx / zl) * (K.fx / zl);
    const double overlap = std::clamp(1.2 - rho / b.R_px, 0.15, 0.7);
    leaf_cover -= area_px * overlap / (kPi * b.R_px * b.R_px);
  }
}

// Step 9: the far background: the next row's canopies, ground and sky. The
// preset's background kind may replace the canopies with bark-coloured
// trunks and dry wood ("bark") or leave the sky behind the tree ("sky").
void add_background(Builder& b, const SynthParams& p) {
  Rng& r = b.rng;
  Background& bg = b.m.background;
  bg.tex_seed = r.seed32();
  bg.ground_y = r.uniform(1.2, 1.6);
  bg.ground_rgb = V(0.3, 0.3, 0.18) * r.uniform(0.8, 1.15);
  const std::string kind = lighting_preset(p.lighting).background;
  // Spreads and counts were set for a D435's view (half-angle tangents 0.52 x
  // 0.39); a wider camera spreads the background over its view, as densely.
  const Intrinsics& K = b.m.camera;
  const double sx = std::max(1.0, K.width / (2 * K.fx) / 0.53), sy = std::max(1.0, K.height / (2 * K.fy) / 0.4);
  auto scaled = [&](int n) { return sx * sy > 1.0 ? int(std::lround(n * sx * sy)) : n; };
  if (kind == "bark") {
    const double z0 = std::max(1.6, b.c.z() + 0.6);
    const int n = scaled(r.integer(30, 42));
    for (int i = 0; i < n; ++i) {
      Blob bl;
      const double z = r.uniform(z0, z0 + 3.0);
      bl.center = V(r.uniform(-0.8, 0.8) * z * sx, r.uniform(-0.5, 0.5) * z * sy, z);
      const double s = r.uniform(0.25, 0.7) * (0.6 + 0.15 * z);
      const bool trunk = r.chance(0.5);  // upright trunks and limbs, else brown wood masses
      bl.radii = trunk ? V(s * 0.35, s * 2.2, s * 0.35) : V(s * r.uniform(0.8, 1.3), s * r.uniform(0.7, 1.1), s * 0.6);
      bl.rgb = V(0.36, 0.27, 0.19) * r.uniform(0.7, 1.25);
      bg.blobs.push_back(bl);
    }
    return;
  }
  if (kind == "sky") {  // looking up into the light: the horizon low, a few far canopies under it
    bg.ground_y = r.uniform(5.0, 8.0);
    const int n = scaled(r.integer(0, 4));
    for (int i = 0; i < n; ++i) {
      Blob bl;
      const double z = r.uniform(4.5, 6.0);
      bl.center = V(r.uniform(-0.75, 0.75) * z * sx, r.uniform(0.25, 0.5) * z, z);
      const double s = r.uniform(0.35, 0.8) * (0.6 + 0.15 * z);
      bl.radii = V(s, s * 0.8, s * 0.6);
      bl.rgb = V(0.12, 0.22, 0.08) * r.uniform(0.7, 1.3);
      bg.blobs.push_back(bl);
    }
    return;
  }
  // against the light the sky behind the next row shows more (fewer canopies)
  const int nblob = scaled(p.lighting == "backlit" ? r.integer(10, 16) : r.integer(22, 34));
  for (int i = 0; i < nblob; ++i) {
    Blob bl;
    const double z = r.uniform(2.2, 6.0);
    bl.center = V(r.uniform(-0.75, 0.75) * z * sx, r.uniform(-0.3, 0.55) * z * sy, z);  // sky shows above
    bl.center.y() = std::min(bl.center.y(), bg.ground_y - 0.2);
    const double s = r.uniform(0.35, 0.9) * (0.6 + 0.15 * z);
    bl.radii = V(s * r.uniform(0.8, 1.3), s * r.uniform(0.7, 1.1), s * 0.6);
    bl.rgb = V(0.12, 0.22, 0.08) * r.uniform(0.7, 1.3);
    bg.blobs.push_back(bl);
  }
}

}  // namespace

SceneModel build_model(const SynthParams& p, int attempt, double cover) {
  if (!parse_fruit_type(p.fruit))
    throw std::invalid_argument("unknown fruit '" + p.fruit + "' (expected apple, lemon or orange)");
  validate_params(p);
  // Variety, cluster size and decoy count: from the seed only, on their own
  // stream, so that every attempt shows the same kind of scene.
  Rng kind(Rng::mix(p.seed, 0xC1A55));
  const auto& varieties = fruit_varieties(p.fruit);
  std::string variety = p.variety;
  if (variety == "auto") {
    const double u = kind.uniform(0, 1);
    variety = p.fruit == "apple" ? (u < 0.35 ? "red" : u < 0.6 ? "bicolour" : u < 0.8 ? "green" : "yellow")
                                 : (u < 0.75 ? varieties[0] : varieties[1]);
  }
  int cluster = p.cluster;
  if (cluster < 0) {
    const double u = kind.uniform(0, 1);
    cluster = u < 0.55 ? 1 : u < 0.75 ? 2 : u < 0.88 ? 3 : u < 0.95 ? 4 : 5;
  }
  int decoys = p.decoys;
  if (decoys < 0) {
    const double u = kind.uniform(0, 1);
    decoys = u < 0.7 ? 0 : u < 0.9 ? 1 : 2;
  }
  Builder b(p, Rng::mix(p.seed, 0x7A11));
  b.variety = variety;
  b.m.variety = variety;
  b.m.sensor = p.sensor;
  b.m.depth_fatten_px = p.depth_fatten_px;
  b.m.depth_mixed_share = p.depth_mixed_share;
  b.m.dark_holes_own_light = p.dark_holes == "sensor";
  b.m.exposure_ev = p.exposure_ev;
  b.m.cast = p.cast;
  place_target(b, p, attempt);
  // Everything after the target depends on the attempt too.
  b.rng = Rng(Rng::mix(p.seed, 1000 + uint64_t(attempt)));
  draw_scene_constants(b, p);
  add_cluster_neighbours(b, cluster);
  add_distractor_fruits(b);
  add_decoys(b, decoys);
  const std::vector<int> limb_segs = add_scaffold_limbs(b);
  add_bearing_branch(b);
  add_side_twigs(b, limb_segs);
  // Front occluders: branches for most of `cover`, leaves for the rest.
  cover = std::clamp(cover, 0.0, 0.9);
  // Leaves take a real share of the cover (in orchards they hide fruit as
  // often as branches do); a branch still crosses the target.
  const double leaf_share = cover > 0.15 ? b.rng.uniform(0.15, 0.6) : 0.0;
  const double branch_cover = cover * (1 - leaf_share);
  const std::vector<int> front_segs = add_front_branches(b, limb_segs, branch_cover);
  add_front_leaves(b, front_segs, cover - branch_cover);
  // Distractors hang on their nearest branch, under a short stem.
  for (auto& f : b.m.fruits)
    if (!f.target) f.parent = b.nearest_branch(f.stem_top);
  add_background(b, p);
  return b.m;
}

}  // namespace pushview::sim
