#include "vfit/body/body_fit.hpp"
#include "vfit/core/error.hpp"

#include <gtest/gtest.h>

using namespace vfit;
using namespace vfit::body;

TEST(BodyFit, ReachesRequestedMeasurementsWithinHalfACentimetre) {
  const FitTargets t{1.60, 0.84, 0.66, 0.92};
  const FitResult r = fit_body(t);
  // Re-measure independently of the fit's own bookkeeping.
  const Measurements m = measure(r.body);
  EXPECT_NEAR(m.height, 1.60, 0.005);
  EXPECT_NEAR(m.bust, 0.84, 0.005);
  EXPECT_NEAR(m.waist, 0.66, 0.005);
  EXPECT_NEAR(m.hips, 0.92, 0.005);
  EXPECT_LE(r.max_residual, 0.005);
}

TEST(BodyFit, ReachesALargerBody) {
  const FitTargets t{1.68, 0.96, 0.78, 1.02};
  const Measurements m = measure(fit_body(t).body);
  EXPECT_NEAR(m.bust, 0.96, 0.005);
  EXPECT_NEAR(m.hips, 1.02, 0.005);
}

TEST(BodyFit, RefusesRequestsOutsideTheModel) {
  FitTargets t;
  t.height = 2.6;
  EXPECT_THROW(fit_body(t), InputError);
  // Each value plausible alone, but a 1.40 m body cannot have a 128 cm bust and a 52 cm waist.
  const FitTargets odd{1.40, 1.28, 0.52, 0.80};
  try {
    fit_body(odd);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("outside the model's range"), std::string::npos);
  }
  EXPECT_THROW(fit_body(FitTargets{}), InputError);
}
