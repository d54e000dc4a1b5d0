#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "cemrl/nn/mlp.h"
#include "cemrl/nn/polyak_update.h"

using namespace cemrl::nn;

namespace {
std::vector<Matrix<float>> values(const ParamList<float>& ps) {
  std::vector<Matrix<float>> v;
  for (const auto& p : ps) v.emplace_back(p.valueMap());
  return v;
}
}  // namespace

TEST(PolyakUpdate, TauOneCopiesTauZeroKeeps) {
  std::mt19937_64 r1(1), r2(2);
  Mlp<float> source({3, 5, 2}, r1), target({3, 5, 2}, r2);
  const auto before = values(target.params());
  polyakUpdate(target.params(), source.params(), 0.0f);
  EXPECT_EQ(values(target.params()), before);
  polyakUpdate(target.params(), source.params(), 1.0f);
  EXPECT_EQ(values(target.params()), values(source.params()));
}

TEST(PolyakUpdate, InterpolatesWithTau) {
  Matrix<double> t = Matrix<double>::Constant(2, 2, 1.0), s = Matrix<double>::Constant(2, 2, 3.0);
  Matrix<double> gt(2, 2), gs(2, 2);
  ParamList<double> tl{{t.data(), gt.data(), 2, 2}}, sl{{s.data(), gs.data(), 2, 2}};
  polyakUpdate(tl, sl, 5e-3);
  EXPECT_NEAR(t(1, 0), 1.0 + 5e-3 * 2.0, 1e-15);
  EXPECT_EQ(s(1, 0), 3.0);  // the source is left alone
}

TEST(PolyakUpdate, MismatchedListsThrow) {
  std::mt19937_64 r(3);
  Mlp<float> a({3, 5, 2}, r), b({3, 6, 2}, r), c({3, 5, 5, 2}, r);
  EXPECT_THROW(polyakUpdate(a.params(), b.params(), 0.5f), std::invalid_argument);
  EXPECT_THROW(polyakUpdate(a.params(), c.params(), 0.5f), std::invalid_argument);
  EXPECT_THROW(polyakUpdate(a.params(), a.params(), 1.5f), std::invalid_argument);
  try {
    polyakUpdate(a.params(), b.params(), 0.5f);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("5 x 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("6 x 3"), std::string::npos) << e.what();
  }
}
