#include "uavplan/cost/cost_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "uavplan/map/equivalent_digital_map.hpp"

namespace uavplan {

namespace {

// Levels of bisection before the error estimate may stop it (8 panels, 17 samples): a
// threat's peak must not hide between the first few samples.
constexpr int min_levels = 3;
constexpr int max_levels = 20;
constexpr int first_panels = 2 << min_levels;  // the samples at levels up to min_levels: u = k / 16

/// Adaptive Simpson on [a, b] of f, with the classic Richardson correction.
template <class F>
double simpson(F& f, double a, double fa, double m, double fm, double b, double fb, double whole, double tol,
               int level) {
  const double lm = 0.5 * (a + m);
  const double rm = 0.5 * (m + b);
  const double flm = f(lm);
  const double frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  if (level >= max_levels || (level >= min_levels && std::abs(delta) <= 15.0 * tol)) {
    return left + right + delta / 15.0;
  }
  return simpson(f, a, fa, lm, flm, m, fm, left, 0.5 * tol, level + 1) +
         simpson(f, m, fm, rm, frm, b, fb, right, 0.5 * tol, level + 1);
}

template <class F>
double integrate(F&& f, double tol) {
  const double fa = f(0.0), fm = f(0.5), fb = f(1.0);
  const double whole = (fa + 4.0 * fm + fb) / 6.0;
  return simpson(f, 0.0, fa, 0.5, fm, 1.0, fb, whole, tol, 1);
}

/// integrate() of integrand(u, p(at(u))) over [0, 1], p the map's threat probability. The
/// first min_levels of bisection always sample u = k / first_panels: those are asked of
/// the map in one call. The bisection's u are the same dyadic numbers, so the same points
/// and values; a deeper sample is asked alone.
template <class At, class Integrand>
double integrate_part(const MapQuery& map, At&& at, Integrand&& integrand, double tol) {
  std::array<Vec3, first_panels + 1> points;
  std::array<double, first_panels + 1> first;
  for (int k = 0; k <= first_panels; ++k) points[k] = at(double(k) / first_panels);
  map.threat_probabilities(points, first);
  auto f = [&](double u) {
    const double slot = u * first_panels;
    const auto k = static_cast<int>(slot);
    return integrand(u, double(k) == slot ? first[k] : map.threat_probability(at(u)));
  };
  return integrate(f, tol);
}

/// integrate_part over `parts` equal parts of [0, 1], each to its share of tol; one part
/// is integrate_part itself, to the bit.
template <class At, class Integrand>
double integrate_probability(const MapQuery& map, At&& at, Integrand&& integrand, double tol, std::size_t parts) {
  if (parts <= 1) return integrate_part(map, at, integrand, tol);
  const double width = 1.0 / double(parts);
  double sum = 0.0;
  for (std::size_t i = 0; i < parts; ++i) {
    const double u0 = double(i) * width;
    sum += width * integrate_part(
                       map, [&](double u) { return at(u0 + u * width); },
                       [&](double u, double p) { return integrand(u0 + u * width, p); }, tol / double(parts));
  }
  return sum;
}

/// A threat grid's spacing when the map has one (the only map with detail between the
/// formulas' smooth fields), else +inf.
double detail_of(const MapQuery& map) {
  const auto* edm = dynamic_cast<const EquivalentDigitalMap*>(&map);
  if (edm && edm->spec().threat_grid) return edm->spec().threat_grid->spacing_m();
  return std::numeric_limits<double>::infinity();
}

/// Most parts a piece is cut into (a 2,000 km leg over a 1 m grid would ask for more).
constexpr std::size_t max_parts = 4096;

}  // namespace

CostModel::CostModel(const MapQuery& map, CostWeights weights)
    : map_(map), weights_(weights), detail_m_(detail_of(map)) {}

std::size_t CostModel::first_parts(double horizontal_m) const noexcept {
  // The first panels of a part (first_panels of them) no wider than the detail.
  const double parts = horizontal_m / (detail_m_ * first_panels);
  if (!(parts > 1.0)) return 1;
  return parts >= double(max_parts) ? max_parts : std::size_t(std::ceil(parts));
}

double CostModel::segment_exposure_m(const Vec3& a, const Vec3& b) const {
  const double len = (b - a).norm();
  if (!(len > 0.0) || !std::isfinite(len)) return 0.0;
  const Vec3 d = b - a;
  return len * integrate_probability(
                   map_, [&](double u) -> Vec3 { return a + u * d; }, [](double, double p) { return p; },
                   exposure_tolerance_m / len, first_parts(std::hypot(d.x(), d.y())));
}

double CostModel::piece_exposure_m(const PathPiece& piece) const {
  const double h = piece.horizontal_length_m;
  if (!(piece.length_m() > 0.0)) return 0.0;
  // p times the 3D length element |dP/du|.
  return integrate_probability(
      map_, [&](double u) { return piece.at(u); },
      [&](double u, double p) { return p * std::hypot(h, piece.z.slope(u)); }, exposure_tolerance_m, first_parts(h));
}

double CostModel::segment_cost(const Vec3& a, const Vec3& b) const {
  const double exposure = weights_.exposure != 0.0 ? segment_exposure_m(a, b) : 0.0;
  return weights_.length * (b - a).norm() + weights_.exposure * exposure;
}

CostBreakdown CostModel::evaluate(std::span<const Vec3> points) const {
  CostBreakdown c;
  for (std::size_t i = 1; i < points.size(); ++i) {
    c.length_m += (points[i] - points[i - 1]).norm();
    c.exposure_m += segment_exposure_m(points[i - 1], points[i]);
  }
  c.total = weights_.length * c.length_m + weights_.exposure * c.exposure_m;
  return c;
}

CostBreakdown CostModel::evaluate(const FlyablePath& path) const {
  CostBreakdown c;
  c.length_m = path.length_m();
  for (const PathPiece& p : path.pieces) c.exposure_m += piece_exposure_m(p);
  c.total = weights_.length * c.length_m + weights_.exposure * c.exposure_m;
  return c;
}

}  // namespace uavplan
