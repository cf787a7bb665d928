#include "emaphm/core/yaml.h"

#include <gtest/gtest.h>

#include <limits>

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
  const Node root = Node::LoadString(
      "motor:\n  resistance: 0.5\n  poles: 4\n  name: bldc\n"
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
  EXPECT_EQ(ErrorOf([&] { (void)root.RequirePositive("r"); }),
            "s.yaml:1:4: 'r': must be > 0, got -1");
  EXPECT_NE(ErrorOf([&] { (void)root.RequireInRange("eff", 0, 1); }).find("must be in [0, 1]"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              root.CheckKeys({"r", "eff", "r2"});
            }).find("s.yaml:4:1: 'r2': duplicate key"),
            std::string::npos);
}

TEST(YamlTest, SyntaxErrorHasPosition) {
  const std::string msg = ErrorOf([] { (void)Node::LoadString("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_EQ(msg.rfind("bad.yaml:2:", 0), 0u) << msg;
  EXPECT_NE(msg.find("YAML syntax error: "), std::string::npos) << msg;
  EXPECT_NE(msg.find("flow sequence that starts at line 1, column 4"), std::string::npos) << msg;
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

// The YAML that users' files rely on, read as yaml-cpp (core's parser before libyaml) read it:
// every tree and position below was checked against yaml-cpp 0.7.
TEST(YamlTest, NullsBooleansNumbersAndQuotedScalars) {
  const Node root = Node::LoadString(
      "a: ~\nb: null\nc: NULL\nd:\ne: 'null'\nf: \"~\"\ng: !!str null\nh: yes\ni: off\n"
      "j: 1.0e-4\nk: .inf\nl: -.Inf\nm: 'it''s'\nn: \"tab\\there\"\n",
      "s.yaml");
  for (const char* key : {"a", "b", "c", "d"}) EXPECT_TRUE(root.Child(key).IsNull()) << key;
  EXPECT_EQ(root.Require<std::string>("e"), "null");
  EXPECT_EQ(root.Require<std::string>("f"), "~");
  EXPECT_EQ(root.Require<std::string>("g"), "null");  // a tag makes it text
  EXPECT_TRUE(root.Require<bool>("h"));
  EXPECT_FALSE(root.Require<bool>("i"));
  EXPECT_DOUBLE_EQ(root.Require<double>("j"), 1.0e-4);
  EXPECT_EQ(root.Require<double>("k"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(root.Require<double>("l"), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(root.Require<std::string>("m"), "it's");
  EXPECT_EQ(root.Require<std::string>("n"), "tab\there");
  EXPECT_EQ(ErrorOf([&] { (void)root.Require<std::string>("a"); }),
            "s.yaml:1:4: 'a': expected a string");
}

TEST(YamlTest, NaNIsNotANumberInAnySpelling) {
  const Node root = Node::LoadString("a: .nan\nb: -nan\nc: nan(1)\n", "s.yaml");
  for (const char* key : {"a", "b", "c"}) {
    EXPECT_NE(ErrorOf([&] { (void)root.Require<double>(key); }).find("got NaN"), std::string::npos)
        << key;
  }
}

TEST(YamlTest, EmptyValueIsPlacedAtTheNextToken) {
  // `b:` has no value: "expected a number" points where the value should have been (the next
  // token, here `c` on line 4 after a comment line), or at the start of the last line at the
  // end of the input.
  const Node root = Node::LoadString("a:\n  b:   # none\n  # more\nc: 1\nd:", "s.yaml");
  EXPECT_EQ(ErrorOf([&] { (void)root.Child("a").Require<double>("b"); }),
            "s.yaml:4:1: 'a.b': expected a number");
  EXPECT_EQ(ErrorOf([&] { (void)root.Require<double>("d"); }),
            "s.yaml:5:1: 'd': expected a number");
  const Node flow = Node::LoadString("m: {x: , y: }\nl:\n  -\n  - 2\n", "f.yaml");
  EXPECT_EQ(flow.Child("m").Child("x").mark().ToString(), "f.yaml:1:8");
  EXPECT_EQ(flow.Child("m").Child("y").mark().ToString(), "f.yaml:1:13");
  EXPECT_EQ(flow.Child("l").Items()[0].mark().ToString(), "f.yaml:4:3");
}

TEST(YamlTest, ColumnsCountBytesAfterNonAsciiText) {
  // "é" is two bytes: the value after "kéy: " starts at byte column 7, `zz` at byte 15.
  const Node root = Node::LoadString("k\xC3\xA9y: x\nn: {\xC3\xA9: 1, b: zz}\n", "u.yaml");
  EXPECT_EQ(root.Child("k\xC3\xA9y").mark().ToString(), "u.yaml:1:7");
  EXPECT_EQ(ErrorOf([&] { (void)root.Child("n").Require<double>("b"); }),
            "u.yaml:2:15: 'n.b': expected a number, got 'zz'");
}

TEST(YamlTest, AnchorsAliasesAndFlowCollections) {
  const Node root = Node::LoadString(
      "base: &b {gain: 2, list: [1, 2]}\ncopy: *b\nseq:\n- - 3\n  - 4\n- {k: v}\n", "a.yaml");
  const Node copy = root.Child("copy");
  EXPECT_EQ(copy.Require<int>("gain"), 2);
  EXPECT_EQ(copy.Child("list").AsDoubleVector(), (std::vector<double>{1, 2}));
  EXPECT_EQ(copy.mark().ToString(), "a.yaml:1:7");  // an alias is its anchored node
  EXPECT_EQ(copy.Child("gain").path(), "copy.gain");
  const auto seq = root.Child("seq").Items();
  ASSERT_EQ(seq.size(), 2u);
  EXPECT_EQ(seq[0].AsDoubleVector(), (std::vector<double>{3, 4}));
  EXPECT_EQ(seq[1].Require<std::string>("k"), "v");
  EXPECT_EQ(ErrorOf([] { (void)Node::LoadString("a: *missing\n", "a.yaml"); }),
            "a.yaml:1:4: YAML syntax error: the referenced anchor 'missing' is not defined");
  EXPECT_NE(ErrorOf([] { (void)Node::LoadString("a: &r [*r]\n", "a.yaml"); }).find("contains it"),
            std::string::npos);
}

TEST(YamlTest, BlockScalarsAndFirstDocumentOnly) {
  const Node root = Node::LoadString(
      "%YAML 1.1\n---\nt: |\n  one\n  two\nu: >-\n  a\n  b\n---\nv: 2\n", "b.yaml");
  EXPECT_EQ(root.Require<std::string>("t"), "one\ntwo\n");
  EXPECT_EQ(root.Require<std::string>("u"), "a b");
  EXPECT_FALSE(root.Has("v"));
}

TEST(YamlTest, EmptyDocumentAndBadEncoding) {
  const Node empty = Node::LoadString("# nothing\n", "e.yaml");
  EXPECT_TRUE(empty.IsNull());
  EXPECT_EQ(empty.mark().ToString(), "e.yaml");
  EXPECT_EQ(ErrorOf([] { (void)Node::LoadString("a: 1\nb: \xFF\n", "l.yaml"); }),
            "l.yaml:2:4: YAML syntax error: invalid leading UTF-8 octet (byte 0xFF)");
}

// The edits --set needs: a value parsed on its own, imported, and assigned at a key path.
TEST(YamlDocumentTest, EditsCreateKeysAndReplaceValues) {
  Document doc = Document::Parse("a:\n  b: 1\nempty:\nlist: [x, y]\n", "d.yaml");
  const int32_t root = doc.root();
  // Replace an existing value: the key keeps its position, the value takes its own.
  doc.Assign(doc.Entry(doc.Entry(root, "a"), "b"), doc.Import(Document::Parse("{c: 5}", "d.yaml")));
  // A null value becomes a map; missing keys are created without a position.
  doc.Assign(doc.Entry(doc.Entry(root, "empty"), "new"),
             doc.Import(Document::Parse("7", "d.yaml")));
  doc.Assign(doc.Entry(doc.Entry(root, "made"), "deep"), doc.Import(Document::Parse("", "d.yaml")));
  doc.Assign(doc.item(doc.value(root, doc.FindEntry(root, "list")), 1),
             doc.Import(Document::Parse("z", "d.yaml")));
  EXPECT_EQ(doc.Entry(doc.value(root, doc.FindEntry(root, "list")), "k"), Document::kNone);
  const Node n(std::move(doc));
  EXPECT_EQ(n.Child("a").Child("b").Require<int>("c"), 5);
  EXPECT_EQ(n.Child("a").Child("b").mark().ToString(), "d.yaml:1:1");  // the value's own text
  EXPECT_EQ(n.Child("empty").Require<int>("new"), 7);
  EXPECT_EQ(n.Child("empty").mark().ToString(), "d.yaml:4:1");  // the null's position, kept
  EXPECT_EQ(n.Child("made").mark().ToString(), "d.yaml");       // created: no position
  EXPECT_TRUE(n.Child("made").Child("deep").IsNull());
  EXPECT_EQ(ErrorOf([&] { (void)n.Child("made").Require<double>("deep"); }),
            "d.yaml: 'made.deep': expected a number");
  std::vector<std::string> list;
  for (const Node& item : n.Child("list").Items()) list.push_back(item.As<std::string>());
  EXPECT_EQ(list, (std::vector<std::string>{"x", "z"}));
  const auto keys = n.Entries();
  ASSERT_EQ(keys.size(), 4u);
  EXPECT_EQ(keys[3].first, "made");
}

TEST(YamlDocumentTest, AssignIsSeenThroughAliases) {
  Document doc = Document::Parse("x: &v 1\ny: *v\n", "d.yaml");
  doc.Assign(doc.Entry(doc.root(), "x"), doc.Import(Document::Parse("2", "d.yaml")));
  const Node n(std::move(doc));
  EXPECT_EQ(n.Require<int>("y"), 2);
}

}  // namespace
}  // namespace emaphm::yaml
