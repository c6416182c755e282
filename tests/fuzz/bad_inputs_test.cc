// Every file of fuzz/bad_inputs/ (the fuzzers' bad-input seeds, one per class
// of docs/design.md#bad-input-classes) goes through the request entry points the server and the CLI
// use (api/json, api/engine) and is rejected with INVALID_ARGUMENT naming the
// field its table row gives, Resolve and Detect alike. The overflowing-*
// files are the regression seeds of the magnitude caps (core/validation/validate.h).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "api/engine.h"
#include "api/json.h"
#include "tests/testing/status_matchers.h"

namespace cdr::api {
namespace {

using ::cdr::testing::StatusIs;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::filesystem::path BadInputsDir() {
  const char* d = std::getenv("CDR_SOURCE_DIR");
  return std::filesystem::path(d != nullptr ? d : CDR_SOURCE_DIR_FALLBACK) / "fuzz" / "bad_inputs";
}

// File name -> the start of the error message: the field path and ": ", or
// "" for the one bad-input seed that is a valid request (no intruders: the
// answer is NO_CONFLICT).
const std::map<std::string, std::string>& Expected() {
  static const auto* kExpected = new std::map<std::string, std::string>{
      {"asymmetric-covariance.json", "encounter.ownship.state.covariance: "},
      {"horizon-over-cap.json", "encounter.horizon_steps: "},
      {"infinite-std-dev.json", "encounter.intruders[0].state.std_dev.vx_mps: "},
      {"mode-index-out-of-range.json", "encounter.ownship.start_mode: "},
      {"no-intruders.json", ""},
      {"no-ownship-state.json", "encounter.ownship.state: "},
      {"non-finite-mean.json", "encounter.ownship.state.mean: "},
      {"non-psd-covariance.json", "encounter.intruders[0].state.covariance: "},
      {"overflowing-magnitudes.json", "encounter.intruders[0].state.std_dev.x_m: "},
      {"overflowing-process-noise.json", "encounter.intruders[0].process_noise.horizontal_mps2: "},
      {"overflowing-velocity.json", "encounter.intruders[0].state.mean: "},
      {"samples-over-cap.json", "options.samples: "},
      {"transition-row-not-summing-to-1.json", "encounter.intruders[0].transition_probabilities[row 1]: "},
      {"truncated.json", "request JSON: "},
      {"unknown-field.json", "request JSON: "},
      {"unreachable-end-mode.json", "encounter.ownship.end_mode: "},
      {"weights-not-summing-to-1.json", "encounter.intruders[0].initial_mode_probabilities: "},
      {"wrong-json-type.json", "request JSON: "},
  };
  return *kExpected;
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FuzzBadInputs, EveryFileHasARowAndEveryRowAFile) {
  std::map<std::string, std::string> missing = Expected();
  for (const auto& entry : std::filesystem::directory_iterator(BadInputsDir())) {
    const std::string name = entry.path().filename().string();
    EXPECT_EQ(missing.erase(name), 1u) << name << " has no row in Expected()";
  }
  for (const auto& [name, field] : missing) ADD_FAILURE() << name << " is missing from fuzz/bad_inputs";
}

TEST(FuzzBadInputs, EachIsRejectedNamingItsField) {
  for (const auto& [name, field] : Expected()) {
    const std::string text = ReadFile(BadInputsDir() / name);
    ASSERT_FALSE(text.empty()) << name;
    const absl::StatusOr<v1::ResolveRequest> request = ParseResolveRequestJson(text);
    if (!request.ok()) {
      EXPECT_THAT(request.status(), StatusIs(absl::StatusCode::kInvalidArgument, StartsWith(field)))
          << name;
      EXPECT_THAT(field, StartsWith("request JSON")) << name << " should parse";
      continue;
    }
    const absl::StatusOr<v1::ResolveResponse> resolved = ResolveRequestProto(*request);
    v1::DetectRequest detect;
    *detect.mutable_encounter() = request->encounter();
    *detect.mutable_options() = request->options();
    const absl::StatusOr<v1::DetectResponse> detected = DetectRequestProto(detect);
    if (field.empty()) {
      ASSERT_TRUE(resolved.ok()) << name << ": " << resolved.status();
      EXPECT_EQ(resolved->termination(), v1::TERMINATION_NO_CONFLICT) << name;
      EXPECT_TRUE(detected.ok()) << name << ": " << detected.status();
      continue;
    }
    EXPECT_THAT(resolved, StatusIs(absl::StatusCode::kInvalidArgument, StartsWith(field))) << name;
    EXPECT_THAT(detected, StatusIs(absl::StatusCode::kInvalidArgument, StartsWith(field))) << name;
  }
}

// The overflow seeds name the cap they broke.
TEST(FuzzBadInputs, OverflowSeedsNameTheCap) {
  for (const auto& [name, field] : Expected()) {
    if (name.rfind("overflowing-", 0) != 0) continue;
    const absl::StatusOr<v1::ResolveRequest> request =
        ParseResolveRequestJson(ReadFile(BadInputsDir() / name));
    ASSERT_TRUE(request.ok()) << name << ": " << request.status();
    EXPECT_THAT(ResolveRequestProto(*request),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("exceeds the cap of")))
        << name;
  }
}

}  // namespace
}  // namespace cdr::api
