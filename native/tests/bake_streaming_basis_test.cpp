#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>

#include "bake/streaming_basis.h"
#include "bake/svd_basis.h"
#include "bake/vertex_error.h"

using namespace fapmuscle;

namespace {

// A take-like sequence: `shapes` random displacement fields mixed by smooth periodic weights,
// plus their squares (a solve is not linear in its FAPs), so the rank is not a small integer.
RowMatrixXf take(int frames, int vertices, int shapes, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.02, 0.3);
  RowMatrixXd fields(2 * shapes, 3 * vertices);
  for (int i = 0; i < fields.size(); ++i) fields.data()[i] = 0.01 * g(rng);
  RowMatrixXd weights(frames, 2 * shapes);
  for (int s = 0; s < shapes; ++s) {
    const double freq = u(rng), phase = 6.28 * u(rng);
    for (int f = 0; f < frames; ++f) {
      const double w = std::sin(freq * f + phase);
      weights(f, s) = w;
      weights(f, shapes + s) = 0.3 * w * w;
    }
  }
  return (weights * fields).cast<float>();
}

// Frames mixing `rank` random shapes with random weights: exactly that rank.
RowMatrixXf low_rank(int frames, int columns, int rank, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  RowMatrixXd shapes(rank, columns), weights(frames, rank);
  for (int i = 0; i < shapes.size(); ++i) shapes.data()[i] = g(rng);
  for (int i = 0; i < weights.size(); ++i) weights.data()[i] = g(rng);
  return (weights * shapes).cast<float>();
}

double max_vertex_error(const RowMatrixXf& d, const SvdBasis& s) {
  RowMatrixXd r = d.cast<double>();
  if (s.basis.rows()) r -= s.coeffs * s.basis;
  return residual_error(r).max;
}

SvdBasis stream(const RowMatrixXf& d, double bound, int max_rank, int chunk, int feed = 7,
                bool background = true) {
  StreamingBasisSettings s;
  s.bound = bound;
  s.max_rank = max_rank;
  s.chunk_frames = chunk;
  s.background = background;
  StreamingBasis b(d.cols(), s);
  for (Eigen::Index r = 0; r < d.rows(); r += feed)
    b.add(d.middleRows(r, std::min<Eigen::Index>(feed, d.rows() - r)));
  return b.finish();
}

}  // namespace

TEST(StreamingBasis, RecoversAnExactLowRankTakeWithItsRank) {
  const RowMatrixXf d = low_rank(300, 600, 5, 1);
  const SvdBasis s = stream(d, 1e-4, 64, 32);
  EXPECT_EQ(s.basis.rows(), 5);
  EXPECT_TRUE(s.bound_met);
  EXPECT_LE(max_vertex_error(d, s), 1e-4);
}

TEST(StreamingBasis, EveryFrameOfALongTakeIsWithinTheBoundAsReported) {
  const RowMatrixXf d = take(1200, 400, 12, 2);
  const double bound = 2e-4;
  const SvdBasis s = stream(d, bound, 128, 64);
  EXPECT_TRUE(s.bound_met);
  const double measured = max_vertex_error(d, s);
  EXPECT_LE(measured, bound * (1 + 1e-4));
  EXPECT_NEAR(measured, s.max_error, 1e-4 * bound);
  EXPECT_DOUBLE_EQ(s.guaranteed_bound, s.max_error);
  for (Eigen::Index i = 0; i < s.coeffs.cols(); ++i)  // each shape's coefficient peaks at +1
    EXPECT_NEAR(s.coeffs.col(i).maxCoeff(), 1.0, 1e-9);
}

TEST(StreamingBasis, MatchesTheInMemoryBasisOnAShortTake) {
  const RowMatrixXf d = take(200, 300, 10, 3);
  const double bound = 2e-4;
  const SvdBasis full = svd_basis(d, bound, 128);
  const SvdBasis s = stream(d, bound, 128, 256);  // the whole take in one chunk
  ASSERT_TRUE(full.bound_met);
  ASSERT_TRUE(s.bound_met);
  EXPECT_LE(s.basis.rows(), full.basis.rows() + 1);
  EXPECT_LE(max_vertex_error(d, s), bound * (1 + 1e-4));
  // The same motion space: each in-memory shape lies in the streaming span (within the bound's
  // order, relative to the shape).
  const Eigen::MatrixXd q = s.basis.transpose().householderQr().householderQ() *
                            Eigen::MatrixXd::Identity(s.basis.cols(), s.basis.rows());
  const Eigen::Index top = std::min<Eigen::Index>(5, full.basis.rows());
  for (Eigen::Index i = 0; i < top; ++i) {
    const Eigen::VectorXd x = full.basis.row(i).transpose();
    const double outside = (x - q * (q.transpose() * x)).norm() / x.norm();
    EXPECT_LT(outside, 1e-2) << "in-memory shape " << i;
  }
}

TEST(StreamingBasis, ALongTakeNeedsFewMoreShapesThanTheInMemoryBasis) {
  const RowMatrixXf d = take(1500, 300, 10, 4);
  const double bound = 2e-4;
  const SvdBasis full = svd_basis(d, bound, 128);
  const SvdBasis s = stream(d, bound, 128, 128);
  ASSERT_TRUE(full.bound_met);
  EXPECT_TRUE(s.bound_met);
  EXPECT_LE(s.basis.rows(), 1.3 * full.basis.rows() + 1);
}

TEST(StreamingBasis, MemoryStaysFlatAsTheTakeGrows) {
  const RowMatrixXf d = take(2000, 500, 8, 5);
  StreamingBasisSettings set;
  set.bound = 2e-4;
  set.chunk_frames = 64;
  StreamingBasis b(d.cols(), set);
  b.add(d.topRows(500));
  const std::size_t early = b.bytes();
  b.add(d.bottomRows(1500));
  const std::size_t late = b.bytes();
  // The take's frames would be 1500 x 3N floats more; only K coefficients per frame are.
  const std::size_t coeffs = 1500 * static_cast<std::size_t>(set.max_rank) * sizeof(float);
  EXPECT_LE(late, early + coeffs);
  EXPECT_LT(late - early, 1500 * static_cast<std::size_t>(d.cols()) * sizeof(float) / 10);
}

TEST(StreamingBasis, HowFramesAreFedDoesNotChangeTheResult) {
  const RowMatrixXf d = take(300, 200, 6, 6);
  const SvdBasis a = stream(d, 1e-4, 64, 50, 1);
  const SvdBasis b = stream(d, 1e-4, 64, 50, 300);
  ASSERT_EQ(a.basis.rows(), b.basis.rows());
  EXPECT_EQ((a.basis - b.basis).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(a.max_error, b.max_error);
}

TEST(StreamingBasis, AnalysingOnASecondThreadGivesTheSameResult) {
  const RowMatrixXf d = take(500, 200, 8, 8);
  const SvdBasis a = stream(d, 1e-4, 64, 40, 7, true);
  const SvdBasis b = stream(d, 1e-4, 64, 40, 7, false);
  ASSERT_EQ(a.basis.rows(), b.basis.rows());
  EXPECT_EQ((a.basis - b.basis).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a.coeffs - b.coeffs).cwiseAbs().maxCoeff(), 0.0);
}

TEST(StreamingBasis, ARankCapStopsShortAndSaysSo) {
  const RowMatrixXf d = take(400, 200, 10, 7);
  const SvdBasis s = stream(d, 1e-6, 4, 64);
  EXPECT_EQ(s.basis.rows(), 4);
  EXPECT_FALSE(s.bound_met);
  EXPECT_TRUE(s.capped);
  EXPECT_GT(s.max_error, 1e-6);
  EXPECT_NEAR(max_vertex_error(d, s), s.max_error, 1e-6 * s.max_error + 1e-9);
}

TEST(StreamingBasis, ABoundFinerThanFloatIsMissedWithoutNoiseShapes) {
  const RowMatrixXf d = low_rank(200, 600, 3, 9);
  const SvdBasis s = stream(d, 0.0, 128, 64);
  EXPECT_LE(s.basis.rows(), 4);  // the three shapes (and at most one of round-off)
  EXPECT_FALSE(s.bound_met);
  EXPECT_FALSE(s.capped);  // more shapes would not help: the warning must not say so
  EXPECT_LT(s.max_error, 1e-4);
}

TEST(StreamingBasis, RejectsNaNFramesAndGoesOn) {
  StreamingBasisSettings set;
  set.bound = 1e-3;
  set.chunk_frames = 4;
  StreamingBasis b(6, set);
  b.add(RowMatrixXf::Ones(3, 6));
  RowMatrixXf bad = RowMatrixXf::Ones(2, 6);
  bad(1, 4) = std::nanf("");
  try {
    b.add(bad);
    FAIL() << "a NaN frame was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 4"), std::string::npos) << e.what();
  }
  b.add(RowMatrixXf::Ones(2, 6));  // nothing of the bad call was kept
  const SvdBasis s = b.finish();
  EXPECT_EQ(s.coeffs.rows(), 5);
  EXPECT_TRUE(s.bound_met);
}

TEST(StreamingBasis, AStillTakeNeedsNoShape) {
  const SvdBasis s = stream(RowMatrixXf::Zero(100, 30), 1e-6, 8, 16);
  EXPECT_EQ(s.basis.rows(), 0);
  EXPECT_EQ(s.coeffs.rows(), 100);
  EXPECT_TRUE(s.bound_met);
}

TEST(StreamingBasis, RejectsBadInput) {
  StreamingBasisSettings s;
  s.bound = 1e-3;
  EXPECT_THROW(StreamingBasis(4, s), std::invalid_argument);
  StreamingBasisSettings neg = s;
  neg.bound = -1;
  EXPECT_THROW(StreamingBasis(3, neg), std::invalid_argument);
  StreamingBasisSettings none = s;
  none.max_rank = 0;
  EXPECT_THROW(StreamingBasis(3, none), std::invalid_argument);
  StreamingBasis b(6, s);
  EXPECT_THROW(b.add(RowMatrixXf::Zero(2, 9)), std::invalid_argument);
  EXPECT_THROW(b.finish(), std::logic_error);  // no frame
  StreamingBasis c(6, s);
  c.add(RowMatrixXf::Ones(2, 6));
  c.finish();
  EXPECT_THROW(c.add(RowMatrixXf::Ones(1, 6)), std::logic_error);
  EXPECT_THROW(c.finish(), std::logic_error);
}
