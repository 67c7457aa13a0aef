// Tests for core/config: parsing, checking, composition and the exact error messages.
#include "seer/core/config.h"

#include <gtest/gtest.h>

#include "seer/core/error.h"

namespace seer {
namespace {

struct Toy {
  int64_t steps = 10;
  double lr = 3e-4;
  bool flag = false;
  std::string mode = "a";
  int threads = 1;
};

ConfigBinder MakeBinder(Toy& t) {
  ConfigBinder b;
  b.Add("train.steps", &t.steps, "steps").Min(1);
  b.Add("train.lr", &t.lr, "learning rate").Range(0, 1);
  b.Add("flag", &t.flag, "a flag");
  b.Add("mode", &t.mode, "a mode").Choices({"a", "b"});
  b.Add("threads", &t.threads, "threads").Range(1, 64);
  return b;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Config, OverridesParseEachType) {
  Toy t;
  auto b = MakeBinder(t);
  b.ApplyOverride("train.steps=1e6");
  b.ApplyOverride("train.lr=0.001");
  b.ApplyOverride("flag=true");
  b.ApplyOverride("mode=b");
  EXPECT_EQ(t.steps, 1000000);
  EXPECT_DOUBLE_EQ(t.lr, 0.001);
  EXPECT_TRUE(t.flag);
  EXPECT_EQ(t.mode, "b");
}

TEST(Config, UnknownKeyNamesNearestAndValidKeys) {
  Toy t;
  auto b = MakeBinder(t);
  EXPECT_EQ(ErrorOf([&] { b.ApplyOverride("train.stesp=5"); }),
            "unknown config key 'train.stesp' (command line); did you mean 'train.steps'? valid "
            "keys: train.steps, train.lr, flag, mode, threads");
}

TEST(Config, BadValuesNameKeyAndSource) {
  Toy t;
  auto b = MakeBinder(t);
  EXPECT_EQ(ErrorOf([&] { b.ApplyOverride("train.steps=ten"); }),
            "config key 'train.steps' (command line): expected an integer, got 'ten'");
  EXPECT_EQ(ErrorOf([&] { b.ApplyOverride("threads=0"); }),
            "config key 'threads' (command line): 0 is out of range [1, 64]");
  EXPECT_EQ(ErrorOf([&] { b.ApplyOverride("train.lr=2"); }),
            "config key 'train.lr' (command line): 2 is out of range [0.0, 1.0]");
  EXPECT_EQ(ErrorOf([&] { b.ApplyOverride("mode=c"); }),
            "config key 'mode' (command line): 'c' is not one of: a, b (did you mean 'a'?)");
  EXPECT_EQ(ErrorOf([&] { b.ApplyOverride("flag=maybe"); }),
            "config key 'flag' (command line): expected true or false, got 'maybe'");
  EXPECT_EQ(ErrorOf([&] { b.ApplyOverride("noequals"); }),
            "argument 'noequals' is not of the form key=value");
  // A failed override leaves the value as it was.
  EXPECT_EQ(t.threads, 1);
  EXPECT_EQ(t.steps, 10);
}

TEST(Config, YamlNestedKeysAndLineNumbers) {
  Toy t;
  auto b = MakeBinder(t);
  b.ApplyYamlText("train:\n  steps: 5\n  lr: 0.5\nmode: b\n", "preset.yaml");
  EXPECT_EQ(t.steps, 5);
  EXPECT_DOUBLE_EQ(t.lr, 0.5);
  EXPECT_EQ(t.mode, "b");
  EXPECT_EQ(ErrorOf([&] { b.ApplyYamlText("train:\n  steps: 5\n  bogus: 1\n", "p.yaml"); }),
            "unknown config key 'train.bogus' (p.yaml:3); did you mean 'train.steps'? valid "
            "keys: train.steps, train.lr, flag, mode, threads");
  EXPECT_EQ(ErrorOf([&] { b.ApplyYamlText("threads: -3\n", "p.yaml"); }),
            "config key 'threads' (p.yaml:1): -3 is out of range [1, 64]");
}

TEST(Config, ResolvedYamlRoundTrips) {
  Toy t;
  auto b = MakeBinder(t);
  b.ApplyOverride("train.lr=0.125");
  b.ApplyOverride("mode=b");
  const std::string yaml = b.ToYaml();
  Toy u;
  auto c = MakeBinder(u);
  c.ApplyYamlText(yaml, "resolved");
  EXPECT_EQ(u.steps, t.steps);
  EXPECT_EQ(u.lr, t.lr);
  EXPECT_EQ(u.mode, "b");
  EXPECT_EQ(c.ToYaml(), yaml);
  EXPECT_NE(yaml.find("train:\n  steps: 10\n  lr: 0.125"), std::string::npos) << yaml;
}

TEST(Config, DoublesRoundTripExactly) {
  Toy t;
  auto b = MakeBinder(t);
  t.lr = 0.1 + 0.2;  // not representable in short decimal
  Toy u;
  auto c = MakeBinder(u);
  c.ApplyYamlText(b.ToYaml(), "resolved");
  EXPECT_EQ(u.lr, t.lr);
}

}  // namespace
}  // namespace seer
