#include "emaphm/core/yaml.h"

#include <gtest/gtest.h>

namespace emaphm::yaml {
namespace {

// Returns the what() of the InputError thrown by f, or "" if none.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(YamlTest, ReadsTypedValues) {
  const Node root = Node::LoadString("motor:\n  resistance: 0.5\n  poles: 4\n  name: bldc\n"
                                     "  enabled: true\n",
                                     "s.yaml");
  const Node motor = root.Child("motor");
  EXPECT_DOUBLE_EQ(motor.Require<double>("resistance"), 0.5);
  EXPECT_EQ(motor.Require<int>("poles"), 4);
  EXPECT_EQ(motor.Require<std::string>("name"), "bldc");
  EXPECT_TRUE(motor.Require<bool>("enabled"));
  EXPECT_DOUBLE_EQ(motor.Get<double>("inductance", 1e-3), 1e-3);
  EXPECT_EQ(motor.Child("resistance").path(), "motor.resistance");
}

TEST(YamlTest, UnknownKeyNamesLineColumnAndSuggestion) {
  const Node root = Node::LoadString("motor:\n  resistence: 0.5\n", "s.yaml");
  const std::string msg = ErrorOf([&] { root.Child("motor").CheckKeys({"resistance", "ke"}); });
  EXPECT_EQ(msg, "s.yaml:2:3: 'motor.resistence': unknown key (did you mean 'resistance'?)");
}

TEST(YamlTest, MissingFieldAndWrongType) {
  const Node root = Node::LoadString("motor:\n  resistance: abc\n", "s.yaml");
  EXPECT_EQ(ErrorOf([&] { (void)root.Child("motor").Require<double>("ke"); }),
            "s.yaml:2:3: 'motor.ke': missing required field");
  EXPECT_EQ(ErrorOf([&] { (void)root.Child("motor").Require<double>("resistance"); }),
            "s.yaml:2:15: 'motor.resistance': expected a number, got 'abc'");
}

TEST(YamlTest, RangeChecksAndDuplicates) {
  const Node root = Node::LoadString("r: -1\neff: 1.5\nr2: 1\nr2: 2\n", "s.yaml");
  EXPECT_EQ(ErrorOf([&] { (void)root.RequirePositive("r"); }), "s.yaml:1:4: 'r': must be > 0, got -1");
  EXPECT_NE(ErrorOf([&] { (void)root.RequireInRange("eff", 0, 1); }).find("must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { root.CheckKeys({"r", "eff", "r2"}); }).find("s.yaml:4:1: 'r2': duplicate key"),
            std::string::npos);
}

TEST(YamlTest, SyntaxErrorHasPosition) {
  const std::string msg = ErrorOf([] { (void)Node::LoadString("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(msg.rfind("bad.yaml:", 0), 0u) << msg;
  EXPECT_NE(msg.find("YAML syntax error"), std::string::npos);
}

TEST(YamlTest, SequencesAndEntriesKeepOrder) {
  const Node root = Node::LoadString("v: [3, 1, 2]\nm: {z: 1, a: 2}\n", "s.yaml");
  EXPECT_EQ(root.Child("v").AsDoubleVector(), (std::vector<double>{3, 1, 2}));
  const auto entries = root.Child("m").Entries();
  ASSERT_EQ(entries.size(), 2u);
  EXPECT_EQ(entries[0].first, "z");
  EXPECT_EQ(entries[1].second.path(), "m.a");
  EXPECT_EQ(root.Child("v").Items()[2].path(), "v[2]");
}

TEST(YamlTest, ClosestMatchIgnoresFarWords) {
  EXPECT_EQ(ClosestMatch("duraton", {"duration", "seed"}), "duration");
  EXPECT_EQ(ClosestMatch("xyzzy", {"duration", "seed"}), "");
}

}  // namespace
}  // namespace emaphm::yaml
