// The app library's option text -> typed values, its flag naming of library errors, and the one
// exit-code policy both CLIs share.
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "spacemesh/app/exit_codes.h"
#include "spacemesh/app/options.h"
#include "spacemesh/app/trace_commands.h"

using namespace spacemesh;
using namespace spacemesh::app;

namespace {

// The message and kind of the Error `f` throws.
template <typename F>
std::pair<std::string, ErrorKind> error_of(F f) {
  try {
    f();
  } catch (const Error& e) {
    return {e.what(), e.kind()};
  }
  ADD_FAILURE() << "no Error thrown";
  return {"", ErrorKind::kInvalidInput};
}

}  // namespace

TEST(AppOptions, Vec3AndSizeParseOrNameTheFlag) {
  const Vec3 v = parse_vec3("1,-2.5,3e2", "--eye");
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[1], -2.5);
  EXPECT_EQ(v[2], 300);
  for (const char* bad : {"1,2", "1,2,3,4", "1,x,3", "nan,0,0", ""}) {
    const auto [message, kind] = error_of([&] { parse_vec3(bad, "--eye"); });
    EXPECT_EQ(message.rfind("--eye", 0), 0u) << bad << ": " << message;
    EXPECT_EQ(kind, ErrorKind::kUsage) << bad;
  }
  const ImageSize size = parse_size("640x480", "--size");
  EXPECT_EQ(size.width, 640);
  EXPECT_EQ(size.height, 480);
  for (const char* bad : {"640", "0x10", "10x16385", "1.5x2", "axb"}) {
    const auto [message, kind] = error_of([&] { parse_size(bad, "--size"); });
    EXPECT_EQ(message.rfind("--size", 0), 0u) << bad << ": " << message;
    EXPECT_EQ(kind, ErrorKind::kUsage) << bad;
  }
}

TEST(AppOptions, ShadeNamesAndTheTexturePath) {
  EXPECT_EQ(parse_shade("depth", "--shade").kind, ShadeKind::kDepth);
  EXPECT_EQ(parse_shade("steps", "--shade").kind, ShadeKind::kSteps);
  const ShadeChoice texture = parse_shade("texture:sky.png", "--shade");
  EXPECT_EQ(texture.kind, ShadeKind::kTexture);
  EXPECT_EQ(texture.texture_path, "sky.png");
  for (const char* bad : {"plaid", "texture:", "Checker"}) {
    const auto [message, kind] = error_of([&] { parse_shade(bad, "--shade"); });
    EXPECT_NE(message.find("--shade must be checker"), std::string::npos) << message;
    EXPECT_EQ(kind, ErrorKind::kUsage);
  }
  EXPECT_NO_THROW(require_positive_steps(1, "--max-steps"));
  EXPECT_EQ(error_of([] { require_positive_steps(0, "--max-steps"); }).first,
            "--max-steps must be at least 1, got 0");
}

TEST(AppOptions, TextureListsGiveOneImagePerBoundaryAndOneForTheRest) {
  const ShadeChoice one = parse_shade("texture:a,b.png", "--shade");  // no '=': one whole path
  EXPECT_EQ(one.texture_path, "a,b.png");
  EXPECT_TRUE(one.boundary_textures.empty());
  const ShadeChoice list = parse_shade("texture:0=sky.png,horizon=h.jpg,rest.png", "--shade");
  EXPECT_EQ(list.kind, ShadeKind::kTexture);
  EXPECT_EQ(list.texture_path, "rest.png");
  EXPECT_EQ(list.boundary_textures, (std::vector<std::pair<std::string, std::string>>{
                                        {"0", "sky.png"}, {"horizon", "h.jpg"}}));
  for (const char* bad :
       {"texture:0=a.png,,b.png", "texture:=a.png", "texture:0=", "texture:a.png,0=b.png,c.png",
        "texture:0=a.png,0=b.png", "texture:0=a.png,"}) {
    const auto [message, kind] = error_of([&] { parse_shade(bad, "--shade"); });
    EXPECT_EQ(message.rfind(std::string("--shade ") + bad + ": ", 0), 0u) << message;
    EXPECT_NE(message.find("KEY=FILE"), std::string::npos) << message;
    EXPECT_EQ(kind, ErrorKind::kUsage);
  }
  EXPECT_EQ(parse_sky_rotation("90", "--sky-rotate"), (std::array<double, 3>{90, 0, 0}));
  EXPECT_EQ(parse_sky_rotation("10,-20,30.5", "--sky-rotate"),
            (std::array<double, 3>{10, -20, 30.5}));
  for (const char* bad : {"", "1,2", "1,2,3,4", "x", "nan", "1,2,"}) {
    const auto [message, kind] = error_of([&] { parse_sky_rotation(bad, "--sky-rotate"); });
    EXPECT_EQ(message.rfind("--sky-rotate", 0), 0u) << bad << ": " << message;
    EXPECT_EQ(kind, ErrorKind::kUsage);
  }
}

TEST(AppOptions, LibraryParameterNamesBecomeFlagsOnlyWhereTheyNameTheParameter) {
  const FlagNames flags = {{"look", "--look"}, {"up", "--up"}, {"fov", "--fov"}};
  const Error parallel(
      "look (0, 0, 1) and up (0, 0, 2) are parallel; the camera has no up "
      "direction",
      ErrorKind::kUsage);
  const Error mapped = with_flag_names(parallel, flags);
  EXPECT_STREQ(mapped.what(),
               "--look (0, 0, 1) and --up (0, 0, 2) are parallel; the camera has no up direction");
  EXPECT_EQ(mapped.kind(), ErrorKind::kUsage);
  EXPECT_STREQ(with_flag_names(Error("fov must be between 0 and 180"), flags).what(),
               "--fov must be between 0 and 180");
  EXPECT_EQ(with_flag_names(Error("fov must be..."), flags).kind(), ErrorKind::kInvalidInput);
  // Not a parameter: a longer word, or the name in the middle of the prose.
  EXPECT_STREQ(with_flag_names(Error("lookup failed and upwards"), flags).what(),
               "lookup failed and upwards");
  EXPECT_STREQ(with_flag_names(Error("camera eye is outside; up is fine"), flags).what(),
               "camera eye is outside; up is fine");
}

TEST(AppExitCodes, ErrorsMapToTheirKindAndOtherExceptionsToOne) {
  std::ostringstream log;
  EXPECT_EQ(run_with_exit_code(
                "tool", [] { return 0; }, log),
            kExitOk);
  EXPECT_EQ(run_with_exit_code(
                "tool", [] { return 1; }, log),
            kExitInvalidInput);
  EXPECT_EQ(run_with_exit_code(
                "tool", []() -> int { throw Error("x.vtu: bad", ErrorKind::kInvalidInput); }, log),
            kExitInvalidInput);
  EXPECT_EQ(run_with_exit_code(
                "tool", []() -> int { throw Error("--size is bad", ErrorKind::kUsage); }, log),
            kExitUsage);
  EXPECT_EQ(run_with_exit_code(
                "tool", []() -> int { throw std::logic_error("oops"); }, log),
            kExitInvalidInput);
  EXPECT_EQ(log.str(),
            "tool: error: x.vtu: bad\ntool: error: --size is bad\ntool: internal error: oops\n");
}

// Load progress: nothing for a load quicker than the quiet time; past it, plain lines (one per
// stage, throttled within one) and a closing line with each stage's time; on a terminal, one
// line rewritten in place.
TEST(LoadReporter, QuietForQuickLoadsThenPlainLinesAndATimedSummary) {
  {
    std::ostringstream log;
    LoadReporter quick(log, "m.vtu", false, 60.0);
    quick.callback()("reading", 0.5);
    quick.finish();
    EXPECT_EQ(log.str(), "");
  }
  std::ostringstream log;
  LoadReporter slow(log, "m.vtu", false, 0.0);
  const LoadProgress progress = slow.callback();
  progress("reading", 0.5);
  progress("reading", 0.75);  // within 2 s of the last line: not printed
  progress("packing", -1);
  slow.finish();
  std::istringstream lines(log.str());
  std::vector<std::string> text;
  for (std::string line; std::getline(lines, line);) text.push_back(line);
  ASSERT_EQ(text.size(), 3u) << log.str();
  EXPECT_EQ(text[0].rfind("spacetrace: loading m.vtu: reading 50% (", 0), 0u) << text[0];
  EXPECT_EQ(text[1].rfind("spacetrace: loading m.vtu: packing (", 0), 0u) << text[1];
  EXPECT_EQ(text[2].rfind("spacetrace: loaded m.vtu in ", 0), 0u) << text[2];
  EXPECT_NE(text[2].find("(reading "), std::string::npos) << text[2];
  EXPECT_NE(text[2].find(" s, packing "), std::string::npos) << text[2];
}

// A stage that tells its fraction also says about how long it has left, from its own rate; the
// closing line uses the operation's own words.
TEST(StageReporter, FractionsGiveTheTimeLeftAndTheWordsAreTheOperations) {
  std::ostringstream log;
  StageReporter writing(log, {"spacemesh", "writing", "wrote"}, "m.vtu", false, 0.0);
  writing.update("writing", 0.5);
  writing.update("writing", 0.01);  // throttled: within 2 s of the last line
  writing.update("checksumming", -1);
  writing.finish();
  std::istringstream lines(log.str());
  std::vector<std::string> text;
  for (std::string line; std::getline(lines, line);) text.push_back(line);
  ASSERT_EQ(text.size(), 3u) << log.str();
  EXPECT_EQ(text[0].rfind("spacemesh: writing m.vtu: writing 50% (", 0), 0u) << text[0];
  EXPECT_NE(text[0].find(" s left)"), std::string::npos) << text[0];
  EXPECT_EQ(text[1].find("left"), std::string::npos) << text[1];  // no fraction, no estimate
  EXPECT_EQ(text[2].rfind("spacemesh: wrote m.vtu in ", 0), 0u) << text[2];
}

TEST(LoadReporter, OnATerminalRewritesOneLineAndEndsIt) {
  std::ostringstream log;
  {
    LoadReporter reporter(log, "m.bases", true, 0.0);
    reporter.callback()("reading", 0.25);
    reporter.callback()("validating", -1);
    // No finish(): a failed load; the open line is still ended.
  }
  const std::string text = log.str();
  EXPECT_EQ(text.rfind("\rspacetrace: loading m.bases: reading 25% (", 0), 0u) << text;
  EXPECT_NE(text.find("\rspacetrace: loading m.bases: validating ("), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1) << text;
  EXPECT_EQ(text.back(), '\n');
}
