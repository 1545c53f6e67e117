// The ring rule every zone and footprint obeys (map/polygon.hpp): no self-crossing.
#include "uavplan/map/polygon.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace uavplan {
namespace {

using Ring = std::vector<Vec2>;

/// Distance from p to the closed segment a-b.
double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = d.squaredNorm() > 0.0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

/// The finder's answer must be true of the ring: two distinct edges, in order, that both
/// hold the reported point. Returns the crossing for known-answer checks.
RingCrossing expect_crossing(const Ring& ring) {
  const auto c = first_self_crossing(ring);
  EXPECT_TRUE(c.has_value());
  if (!c) return {};
  const std::size_t n = ring.front() == ring.back() ? ring.size() - 1 : ring.size();
  EXPECT_LT(c->first_edge, c->second_edge);
  EXPECT_LT(c->second_edge, n);
  for (const std::size_t e : {c->first_edge, c->second_edge}) {
    EXPECT_LT(distance_to_segment(c->point, ring[e], ring[(e + 1) % n]), 1e-9)
        << "edge " << e << " does not hold (" << c->point.x() << ", " << c->point.y() << ")";
  }
  return *c;
}

const Ring square{{0, 0}, {4, 0}, {4, 4}, {0, 4}};

TEST(FirstSelfCrossing, SquareListedTwice) {
  Ring twice = square;
  twice.insert(twice.end(), square.begin(), square.end());
  const RingCrossing c = expect_crossing(twice);
  // Edge 3 (0, 4)-(0, 0) ends at vertex 4, the second copy of vertex 0, on edge 0.
  EXPECT_EQ(c.first_edge, 0u);
  EXPECT_EQ(c.second_edge, 3u);
  EXPECT_EQ(c.point, Vec2(0, 0));
}

TEST(FirstSelfCrossing, SquareListedTwiceAndClosed) {
  Ring twice = square;
  twice.insert(twice.end(), square.begin(), square.end());
  twice.push_back(square.front());  // the closing vertex does not hide the doubling
  EXPECT_EQ(expect_crossing(twice).second_edge, 3u);
}

TEST(FirstSelfCrossing, Pentagram) {
  // Every second vertex of a regular pentagon: edge 0 first crosses edge 2.
  Ring star;
  for (int k = 0; k < 5; ++k) {
    const double a = std::numbers::pi / 2 + k * 4 * std::numbers::pi / 5;
    star.emplace_back(std::cos(a), std::sin(a));
  }
  const RingCrossing c = expect_crossing(star);
  EXPECT_EQ(c.first_edge, 0u);
  EXPECT_EQ(c.second_edge, 2u);
  // Edge 2 is the star's horizontal bar at y = sin(90 + 288 deg) = sin(18 deg).
  EXPECT_NEAR(c.point.y(), std::sin(std::numbers::pi / 10), 1e-12);
}

TEST(FirstSelfCrossing, Keyhole) {
  // An outer square and an inner one joined by a seam walked both ways: a hole the
  // even-odd rule cannot tell from the zone.
  const Ring keyhole{{0, 0}, {4, 0}, {4, 4}, {0, 4}, {0, 0}, {1, 1}, {1, 3}, {3, 3}, {3, 1}, {1, 1}};
  const RingCrossing c = expect_crossing(keyhole);
  EXPECT_EQ(c.first_edge, 0u);
  EXPECT_EQ(c.point, Vec2(0, 0));
}

TEST(FirstSelfCrossing, BowTie) {
  const RingCrossing c = expect_crossing({{0, 0}, {2, 2}, {2, 0}, {0, 2}});
  EXPECT_EQ(c.first_edge, 0u);
  EXPECT_EQ(c.second_edge, 2u);
  EXPECT_EQ(c.point, Vec2(1, 1));
}

TEST(FirstSelfCrossing, FigureEightTouchingAtOneVertex) {
  expect_crossing({{0, 0}, {2, 0}, {1, 1}, {2, 2}, {0, 2}, {1, 1}});
}

TEST(FirstSelfCrossing, VertexRepeatedInARow) {
  const RingCrossing c = expect_crossing({{0, 0}, {4, 0}, {4, 0}, {4, 4}, {0, 4}});
  EXPECT_EQ(c.point, Vec2(4, 0));
}

TEST(FirstSelfCrossing, NeighbouringEdgeFoldsBack) {
  // A spike: edge 2 (4, 4)-(4, 2) runs back down edge 1 (4, 0)-(4, 4), its neighbour;
  // they overlap from (4, 2) up to their shared vertex.
  const RingCrossing c = expect_crossing({{0, 0}, {4, 0}, {4, 4}, {4, 2}, {4, 6}, {0, 6}});
  EXPECT_EQ(c.first_edge, 1u);
  EXPECT_EQ(c.second_edge, 2u);
  EXPECT_EQ(c.point, Vec2(4, 2));
}

TEST(FirstSelfCrossing, CollinearEdgesThatOverlap) {
  // Edge 4 (2, 0)-(6, 0) runs along edge 0 (0, 0)-(3, 0) from x = 2 to 3; edge 3, which
  // comes down to (2, 0), already touches edge 0 there.
  const RingCrossing c = expect_crossing({{0, 0}, {3, 0}, {3, 1}, {2, 1}, {2, 0}, {6, 0}, {6, -1}, {0, -1}});
  EXPECT_EQ(c.first_edge, 0u);
  EXPECT_EQ(c.second_edge, 3u);
  EXPECT_EQ(c.point, Vec2(2, 0));
}

TEST(FirstSelfCrossing, SimpleConcaveRingIsAccepted) {
  // A U, and a ring with a notch whose two bottom edges are collinear but apart.
  EXPECT_FALSE(first_self_crossing(Ring{{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}}));
  EXPECT_FALSE(first_self_crossing(Ring{{0, 0}, {2, 0}, {2, 1}, {3, 1}, {3, 0}, {5, 0}, {5, -1}, {0, -1}}));
}

TEST(FirstSelfCrossing, RingClosedByRepeatingItsFirstVertexIsAccepted) {
  Ring closed = square;
  closed.push_back(square.front());
  EXPECT_FALSE(first_self_crossing(closed));
  EXPECT_FALSE(first_self_crossing(square));
  // Either way round, and a triangle, whose edges are all neighbours.
  EXPECT_FALSE(first_self_crossing(Ring(square.rbegin(), square.rend())));
  EXPECT_FALSE(first_self_crossing(Ring{{0, 0}, {1, 0}, {0, 1}, {0, 0}}));
}

TEST(FirstSelfCrossing, FineCircleIsAccepted) {
  // Many short edges, each beside neighbours in the sweep: none may be taken for a crossing.
  Ring circle;
  for (int k = 0; k < 2000; ++k) {
    const double a = 2 * std::numbers::pi * k / 2000;
    circle.emplace_back(5000 * std::cos(a) + 12345.6, 5000 * std::sin(a) - 789.0);
  }
  EXPECT_FALSE(first_self_crossing(circle));
}

TEST(FirstSelfCrossing, SameAnswerWhereverTheRingIsOpened) {
  // The lowest pair is reported, not the first the sweep meets: shifting the start
  // vertex renumbers the edges by the same shift.
  const Ring bow{{0, 0}, {2, 2}, {2, 0}, {0, 2}, {-1, 1}};
  for (std::size_t shift = 0; shift < bow.size(); ++shift) {
    Ring r;
    for (std::size_t i = 0; i < bow.size(); ++i) r.push_back(bow[(i + shift) % bow.size()]);
    const RingCrossing c = expect_crossing(r);
    EXPECT_EQ(c.point, Vec2(1, 1)) << shift;
  }
}

TEST(RingIsCollinear, LineButNotBowTie) {
  EXPECT_TRUE(ring_is_collinear(Ring{{0, 0}, {1, 1}, {3, 3}}));
  EXPECT_TRUE(ring_is_collinear(Ring{{0, 0}, {1e4, 1}, {2e4, 2}, {0, 0}}));
  // Zero signed area, yet not a line: left to first_self_crossing.
  EXPECT_FALSE(ring_is_collinear(Ring{{0, 0}, {2, 2}, {2, 0}, {0, 2}}));
  EXPECT_FALSE(ring_is_collinear(square));
}

}  // namespace
}  // namespace uavplan
