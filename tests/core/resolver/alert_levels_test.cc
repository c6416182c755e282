// Alert levels (core/resolver/alert_levels.h): the mapping against a direct
// reading of its definition on random PC rows and thresholds, hand-worked
// cases, the implied-lower-levels property, and validation with field paths.
#include "core/resolver/alert_levels.h"

#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/resolver/prepared_encounter.h"
#include "tests/testing/status_matchers.h"

namespace cdr {
namespace {

using ::cdr::testing::IsOk;
using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;

// Does `t` apply at some step? Returns the first such step, or 0.
int FirstStepMeeting(const std::vector<double>& pc, double step_s, const AlertThreshold& t) {
  for (size_t n = 1; n <= pc.size(); ++n)
    if (pc[n - 1] >= t.min_pc && n * step_s <= t.max_time_s) return static_cast<int>(n);
  return 0;
}

TEST(AlertLevels, HandWorkedRowsUnderTheDefaults) {
  const AlertOptions d;  // preventive 1e-4 / 55 s, corrective 1e-3 / 55 s, warning 1e-3 / 25 s
  // T = 5 s: steps at 5, 10, ..., 50 s.
  EXPECT_EQ(ClassifyAlert(std::vector<double>(10, 0.0), 5, d).level, AlertLevel::kNone);
  EXPECT_EQ(ClassifyAlert(std::vector<double>(10, 0.0), 5, d).step, 0);
  std::vector<double> pc(10, 0.0);
  pc[8] = 5e-4;  // step 9, 45 s: preventive only
  EXPECT_EQ(ClassifyAlert(pc, 5, d).level, AlertLevel::kPreventive);
  EXPECT_EQ(ClassifyAlert(pc, 5, d).step, 9);
  pc[7] = 2e-3;  // step 8, 40 s: corrective
  EXPECT_EQ(ClassifyAlert(pc, 5, d).level, AlertLevel::kCorrective);
  EXPECT_EQ(ClassifyAlert(pc, 5, d).step, 8);
  pc[4] = 1e-3;  // step 5, 25 s: at the warning time, PC at the threshold: warning
  EXPECT_EQ(ClassifyAlert(pc, 5, d).level, AlertLevel::kWarning);
  EXPECT_EQ(ClassifyAlert(pc, 5, d).step, 5);
  // With T = 10 s the same step 5 is 50 s away: corrective from step 5.
  EXPECT_EQ(ClassifyAlert(pc, 10, d).level, AlertLevel::kCorrective);
  EXPECT_EQ(ClassifyAlert(pc, 10, d).step, 5);
  // PC beyond every alerting time: none.
  std::vector<double> late(12, 0.0);
  late[11] = 0.5;  // 60 s
  EXPECT_EQ(ClassifyAlert(late, 5, d).level, AlertLevel::kNone);
}

TEST(AlertLevels, MatchTheDefinitionOnRandomRowsAndLowerLevelsAlwaysHold) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int counts[4] = {0, 0, 0, 0};
  for (int k = 0; k < 2000; ++k) {
    AlertOptions o;
    double pcs[3] = {std::pow(10, -5 + 4 * u(rng)), std::pow(10, -5 + 4 * u(rng)),
                     std::pow(10, -5 + 4 * u(rng))};
    double times[3] = {5 + 60 * u(rng), 5 + 60 * u(rng), 5 + 60 * u(rng)};
    std::sort(pcs, pcs + 3);
    std::sort(times, times + 3, std::greater<>());
    o.preventive = {pcs[0], times[0]};
    o.corrective = {pcs[1], times[1]};
    o.warning = {pcs[2], times[2]};
    ASSERT_THAT(ValidateAlertOptions(o), IsOk());
    const double step_s = u(rng) < 0.5 ? 5.0 : 10.0;
    std::vector<double> pc(1 + rng() % 12);
    for (double& v : pc) v = u(rng) < 0.5 ? 0.0 : std::pow(10, -6 + 6 * u(rng));
    const Alert got = ClassifyAlert(pc, step_s, o);
    const AlertThreshold* levels[3] = {&o.preventive, &o.corrective, &o.warning};
    AlertLevel want = AlertLevel::kNone;
    int want_step = 0;
    for (int l = 0; l < 3; ++l)
      if (int s = FirstStepMeeting(pc, step_s, *levels[l]); s > 0) {
        want = static_cast<AlertLevel>(l + 1);
        want_step = s;
      }
    ASSERT_EQ(got.level, want) << "case " << k;
    ASSERT_EQ(got.step, want_step) << "case " << k;
    for (int l = 0; l < static_cast<int>(got.level); ++l)
      EXPECT_GT(FirstStepMeeting(pc, step_s, *levels[l]), 0) << "case " << k << " level " << l;
    ++counts[static_cast<int>(got.level)];
  }
  for (int c : counts) EXPECT_GE(c, 100);  // every level is exercised
}

TEST(AlertLevels, APlanTakesTheHighestIntruderLevelAtItsEarliestStep) {
  const AlertOptions d;
  const std::vector<std::vector<double>> pc = {
      {0, 0, 0, 0, 0, 0, 0, 2e-3, 0, 0},   // corrective from step 8
      {0, 0, 0, 0, 0, 0, 3e-3, 0, 0, 0},   // corrective from step 7
      {0, 0, 5e-4, 0, 0, 0, 0, 0, 0, 0}};  // preventive from step 3
  const PlanAlerts a = ClassifyPlanAlerts(pc, 5, d);
  ASSERT_EQ(a.intruders.size(), 3u);
  EXPECT_EQ(a.intruders[0].level, AlertLevel::kCorrective);
  EXPECT_EQ(a.intruders[2].level, AlertLevel::kPreventive);
  EXPECT_EQ(a.overall.level, AlertLevel::kCorrective);
  EXPECT_EQ(a.overall.step, 7);
  EXPECT_EQ(ClassifyPlanAlerts({}, 5, d).overall.level, AlertLevel::kNone);
}

TEST(AlertLevels, ValidationRequiresOrderedFiniteThresholdsAndNamesTheField) {
  EXPECT_THAT(ValidateAlertOptions(AlertOptions{}), IsOk());
  AlertOptions o;
  o.corrective.min_pc = 1e-5;  // below preventive's 1e-4
  EXPECT_THAT(ValidateAlertOptions(o),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("options.alerts.corrective.min_pc: 1e-05 is below preventive")));
  o = {};
  o.warning.max_time_s = 60;  // above corrective's 55 s
  EXPECT_THAT(ValidateAlertOptions(o),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("options.alerts.warning.max_time_s: 60 is above corrective")));
  o = {};
  o.preventive.min_pc = 0;
  EXPECT_THAT(ValidateAlertOptions(o), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("options.alerts.preventive.min_pc")));
  o = {};
  o.warning.min_pc = 1.5;
  EXPECT_THAT(ValidateAlertOptions(o), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("options.alerts.warning.min_pc")));
  o = {};
  o.corrective.max_time_s = std::nan("");
  EXPECT_THAT(ValidateAlertOptions(o), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("options.alerts.corrective.max_time_s")));
  o = {};
  o.warning.max_time_s = -1;
  EXPECT_THAT(ValidateAlertOptions(o), StatusIs(absl::StatusCode::kInvalidArgument,
                                                HasSubstr("options.alerts.warning.max_time_s")));
  // Resolver options carry them: ValidateOptions reports the same error.
  ResolverOptions r;
  r.alerts.corrective.min_pc = 1e-5;
  EXPECT_THAT(ValidateOptions(r), StatusIs(absl::StatusCode::kInvalidArgument,
                                           HasSubstr("options.alerts.corrective.min_pc")));
  // Equal thresholds are ordered.
  o = {};
  o.preventive = o.corrective = o.warning = {0.01, 30};
  EXPECT_THAT(ValidateAlertOptions(o), IsOk());
}

}  // namespace
}  // namespace cdr
