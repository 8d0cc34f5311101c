// Diagnostics as a user sees them: several problems in one pass, each at its file:line:col,
// did-you-mean suggestions, and no crash (always an error or a world) on mangled input.
#include <gtest/gtest.h>

#include <cstdint>

#include "test_util.hpp"

namespace cmasim {
namespace {

using test::has_error;

TEST(Diagnostics, ManyErrorsInOnePass) {
  const std::string yaml =
      "duration: -1\n"                                                                 // 1
      "arena: {size: [4, 4, 4]}\n"                                                     // 2
      "physics: {rate: 240, gravty: [0, 0, -9.81]}\n"                                  // 3
      "obstacles:\n"                                                                   // 4
      "  - {shape: sphere, radius: -0.5, position: [2, 2, 2]}\n"                       // 5
      "  - {shape: cube, size: [1, 1, 1], position: [1, 1, 1]}\n"                      // 6
      "communities:\n"                                                                 // 7
      "  - {name: a, model: quad1kgg, count: 2, start: [1, 1, 1], goal: [3, 3, 3]}\n"  // 8
      "planner: {type: cma, vmax: 0}\n";                                               // 9
  Diagnostics diag;
  EXPECT_EQ(test::load_text(yaml, diag), nullptr);
  EXPECT_TRUE(has_error(diag, 1, 11, "'duration' must be > 0 s, got -1")) << test::dump(diag);
  EXPECT_TRUE(has_error(diag, 3, 22, "unknown key 'gravty' in 'physics'; did you mean 'gravity'?"))
      << test::dump(diag);
  EXPECT_TRUE(has_error(diag, 5, 29, "'radius' must be > 0 m, got -0.5")) << test::dump(diag);
  EXPECT_TRUE(has_error(diag, 6, 13, "unknown shape 'cube'")) << test::dump(diag);
  EXPECT_TRUE(has_error(diag, 8, 22, "unknown model 'quad1kgg'; did you mean 'quad1kg'?"))
      << test::dump(diag);
  EXPECT_TRUE(has_error(diag, 9, 28, "'planner.vmax' must be in (0, 100] m/s, got 0"))
      << test::dump(diag);
  EXPECT_EQ(diag.error_count(), 6) << test::dump(diag);
}

TEST(Diagnostics, FormatIsFileLineColumn) {
  Diagnostics diag;
  EXPECT_EQ(test::load_text("duration: 1\narena: {size: [4, 4, 4]}\nseeed: 3\n", diag), nullptr);
  ASSERT_EQ(diag.all().size(), 1u);
  EXPECT_EQ(format_diagnostic(diag.all()[0]),
            "inline.yaml:3:1: error: unknown key 'seeed' in the world; did you mean 'seed'?");
}

TEST(Diagnostics, DidYouMeanEverywhere) {
  struct Case {
    std::string yaml;
    std::string suggestion;
  };
  const std::string head = "duration: 1\narena: {size: [8, 8, 8]}\n";
  const Case cases[] = {
      {head + "recrd: {rate: 30}\n", "did you mean 'record'?"},
      {head + "arena2: 1\n", "did you mean 'arena'?"},
      {head + "obstacles: [{shape: sphere, raduis: 1, position: [4, 4, 4]}]\n",
       "did you mean 'radius'?"},
      {head + "obstacles: [{shape: cilinder, radius: 1, height: 1, position: [4, 4, 4]}]\n",
       "did you mean 'cylinder'?"},
      {head + "obstacles: [{random: {cont: 3}}]\n", "did you mean 'count'?"},
      {head + "communities: [{name: a, model: crazyflie2, count: 1, strat: [1, 1, 1], goal: [2, 2, "
              "2]}]\n",
       "did you mean 'start'?"},
      {head + "planner: {type: straigth}\n", "did you mean 'straight'?"},
      {head + "planner: {type: cma, alowance: 1}\n", "did you mean 'allowance'?"},
      {head + "planner: {type: cma, weight: {goal: 1}}\n", "did you mean 'weights'?"},
      {head + "render: {cameras: [{name: c, position: [1, 1, 1], lookat: [2, 2, 2]}]}\n",
       "did you mean 'look_at'?"},
  };
  for (const Case& c : cases) {
    Diagnostics diag;
    EXPECT_EQ(test::load_text(c.yaml, diag), nullptr) << c.yaml;
    bool found = false;
    for (const Diagnostic& d : diag.all())
      found = found || d.message.find(c.suggestion) != std::string::npos;
    EXPECT_TRUE(found) << c.yaml << test::dump(diag);
  }
}

TEST(Diagnostics, WarningsDoNotFailTheLoad) {
  Diagnostics diag;
  // A dynamic sphere whose surface starts beyond the ceiling: a warning, not an error.
  const auto w = test::load_text(
      "duration: 1\narena: {size: [8, 8, 8]}\n"
      "obstacles: [{shape: sphere, radius: 1, position: [4, 4, 7.5]}]\n",
      diag);
  ASSERT_NE(w, nullptr) << test::dump(diag);
  ASSERT_EQ(diag.all().size(), 1u);
  EXPECT_EQ(diag.all()[0].severity, Severity::Warning);
  EXPECT_EQ(diag.all()[0].loc.line, 3);
}

// Deterministic mangling of a valid world: every result is either a world with no errors or
// no world with at least one error, and nothing crashes (ASan runs this too).
TEST(Diagnostics, MangledInputNeverCrashes) {
  const std::string good =
      "name: m\nseed: 3\nduration: 10\nphysics: {rate: 240}\narena: {size: [10, 10, 5]}\n"
      "obstacles:\n  - {shape: box, size: [1, 1, 1], position: [5, 5, 2]}\n"
      "  - {random: {count: 5, radius: [0.2, 0.4], speed: [0, 1]}}\n"
      "communities:\n  - {name: a, model: crazyflie2, count: 3, start: [1, 1, 1], goal: [8, 8, "
      "3]}\n"
      "planner: {type: cma, weights: {goal: 2}}\nrender: {cameras: [{name: c, position: [1, 1, 1], "
      "look_at: [2, 2, 2]}]}\n";
  std::uint64_t state = 12345;
  const auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 33;
  };
  const std::string alphabet = "{}[],:- \n#&*!|>'\"%@`0123456789.eE+abcxyz";
  int loaded = 0;
  for (int i = 0; i < 400; ++i) {
    std::string text = good;
    const int edits = 1 + static_cast<int>(next() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t pos = next() % text.size();
      switch (next() % 3) {
        case 0:
          text.erase(pos, 1 + next() % 3);
          break;
        case 1:
          text.insert(pos, 1, alphabet[next() % alphabet.size()]);
          break;
        default:
          text[pos] = static_cast<char>(next() % 256);
          break;
      }
    }
    Diagnostics diag;
    const auto w = test::load_text(text, diag);
    EXPECT_EQ(w == nullptr, diag.has_errors()) << text;
    loaded += w != nullptr;
  }
  // Sanity of the generator itself: some mutations are harmless (inside comments, names...).
  EXPECT_GT(loaded, 0);
  EXPECT_LT(loaded, 400);
}

}  // namespace
}  // namespace cmasim
