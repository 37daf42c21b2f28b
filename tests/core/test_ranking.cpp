// Equation (1) against values computed by hand.
#include <catch2/catch.hpp>

#include "core/ranking.hpp"

using namespace geograsp;

namespace {
Candidate cand(Vec3 p, Vec3 n, float curvature) {
  Candidate c;
  c.point = p;
  c.surface.valid = true;
  c.surface.normal = n.normalized();
  c.surface.curvature = curvature;
  return c;
}
}  // namespace

TEST_CASE("equation (1) from its terms", "[ranking]") {
  // r1 = 0.75 + 0.5 - (0.1 - 0.2) * 10 = 2.25; r2 = 0.9 + 0.7 + 0.9 + 0.6 - 0.3 = 2.8
  const PairScore s = score({0.25, 0.5}, {0.1, 0.3}, {0.9, 0.6}, 0.1, 1.5, 1.0);
  CHECK(s.r1 == Approx(2.25));
  CHECK(s.r2 == Approx(2.8));
  CHECK(s.rank == Approx(1.5 * 2.25 + 2.8));

  // The best configuration: 4 points on each part; with w1 = w2 = 1 the paper's maximum of 8.
  const PairScore best = score({0, 0}, {0, 0}, {1, 1}, 0.0, 1.0, 1.0);
  CHECK(best.r1 == Approx(4.0));
  CHECK(best.r2 == Approx(4.0));
  CHECK(best.rank == Approx(8.0));

  // The worst: far from gamma, curved, w along the axis, one normal aligned and one not.
  const PairScore worst = score({1, 1}, {1, 1}, {1, 0}, 1.0, 1.0, 1.0);
  CHECK(worst.r1 == Approx(-8.0));
  CHECK(worst.r2 == Approx(0.0));
}

TEST_CASE("a pair scored from its geometry", "[ranking]") {
  // Contacts across x, normals along x, cutting plane y = 0: perpendicular and antipodal.
  Plane gamma;
  gamma.normal = Vec3::UnitY();
  gamma.offset = 0;
  const std::vector<Candidate> q1 = {cand({-0.05f, 0, 0}, {1, 0, 0}, 0.01f)};
  const std::vector<Candidate> q2 = {cand({0.05f, 0, 0}, {-1, 0, 0}, 0.01f)};
  const Ranking r = rank_pairs(q1, q2, gamma, {});
  REQUIRE(r.best.size() == 1);
  CHECK(r.best[0].score.cos_beta == Approx(0.0).margin(1e-9));
  CHECK(r.best[0].score.cos_alpha[0] == Approx(1.0));
  CHECK(r.best[0].score.rank == Approx(1.5 * 4 + 4));  // single candidates scale to 0
  CHECK(r.best[0].width_m == Approx(0.1));

  // A 45 degree tilt of w against gamma: cos(beta) = sin(45) and cos(alpha) = cos(45).
  const std::vector<Candidate> q2b = {cand({0.05f, 0.1f, 0}, {-1, 0, 0}, 0.01f)};
  const Ranking rb = rank_pairs(q1, q2b, gamma, {});
  REQUIRE(rb.best.size() == 1);
  const double c45 = std::sqrt(0.5);
  CHECK(rb.best[0].score.cos_beta == Approx(c45));
  CHECK(rb.best[0].score.r1 == Approx(2.0 - (c45 - 0.2) * 10.0));
  CHECK(rb.best[0].score.r2 == Approx(2.0 + 2 * c45));
}

TEST_CASE("per-area scaling, amplitude, ties and top-k", "[ranking]") {
  Plane gamma;
  gamma.normal = Vec3::UnitY();
  // Area 1: on the plane (d = 0) and 2 cm off it (d = 1 after scaling); curvatures 0.0 and 0.1.
  const std::vector<Candidate> q1 = {cand({-0.05f, 0.0f, 0}, {1, 0, 0}, 0.0f),
                                     cand({-0.05f, 0.02f, 0}, {1, 0, 0}, 0.1f)};
  const std::vector<Candidate> q2 = {cand({0.05f, 0.0f, 0}, {-1, 0, 0}, 0.0f),
                                     cand({0.05f, 0.02f, 0}, {-1, 0, 0}, 0.1f)};
  RankingOptions o;
  o.top_k = 4;
  const Ranking r = rank_pairs(q1, q2, gamma, o);
  REQUIRE(r.best.size() == 4);
  CHECK(r.evaluated == 4);
  // Best: both on the plane.
  CHECK(r.best[0].first == 0);
  CHECK(r.best[0].second == 0);
  CHECK(r.best[0].score.rank == Approx(10.0));
  // Both off the plane: parallel to gamma again, but d = 1 and lambda = 1 on both.
  CHECK(r.best[1].first == 1);
  CHECK(r.best[1].second == 1);
  CHECK(r.best[1].score.r1 == Approx(2.0));
  CHECK(r.best[1].score.r2 == Approx(2.0));
  // The two crossed pairs tie exactly: the first found (i = 0, j = 1) comes first.
  CHECK(r.best[2].score.rank == Approx(r.best[3].score.rank));
  CHECK(r.best[2].first == 0);
  CHECK(r.best[2].second == 1);
  CHECK(r.best[3].first == 1);
  CHECK(r.best[3].second == 0);

  // Top-1 keeps only the best; a small amplitude discards every pair.
  o.top_k = 1;
  CHECK(rank_pairs(q1, q2, gamma, o).best.size() == 1);
  o.max_amplitude_m = 0.05;
  const Ranking narrow = rank_pairs(q1, q2, gamma, o);
  CHECK(narrow.best.empty());
  CHECK(narrow.too_wide == 4);
  CHECK(narrow.narrowest_m == Approx(0.1));
}

TEST_CASE("candidates without a surface are never ranked", "[ranking]") {
  Plane gamma;
  gamma.normal = Vec3::UnitY();
  std::vector<Candidate> q1 = {cand({-0.05f, 0, 0}, {1, 0, 0}, 0.0f)};
  q1[0].surface.valid = false;
  const std::vector<Candidate> q2 = {cand({0.05f, 0, 0}, {-1, 0, 0}, 0.0f)};
  const Ranking r = rank_pairs(q1, q2, gamma, {});
  CHECK(r.best.empty());
  CHECK(r.unusable == 1);
}
