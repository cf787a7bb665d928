#pragma once
// Helpers shared by the design tests.
#include <gtest/gtest.h>

#include <string>

#include "emaphm/design/compiled_model.h"

namespace emaphm::design::testing {

/// Loads and compiles YAML text; fails the test (and returns an empty model) on any problem.
inline CompiledModel FromYaml(const std::string& text, const std::string& name = "test.yaml") {
  Problems problems;
  Model model = LoadModelString(text, name, &problems);
  CompiledModel cm;
  if (problems.ok()) cm = Compile(std::move(model), &problems);
  for (const InputError& e : problems.errors) ADD_FAILURE() << e.what();
  return cm;
}

/// All problems (load + compile) of YAML text, as what() strings.
inline std::vector<std::string> ErrorsOf(const std::string& text,
                                         const std::string& name = "bad.yaml") {
  Problems problems;
  Model model = LoadModelString(text, name, &problems);
  Problems more;
  (void)Compile(std::move(model), &more);
  std::vector<std::string> out;
  for (const InputError& e : problems.errors) out.push_back(e.what());
  for (const InputError& e : more.errors) out.push_back(e.what());
  return out;
}

inline int32_t ModeIndex(const CompiledModel& m, const std::string& id) {
  std::string kind;
  int32_t index = -1;
  EXPECT_TRUE(m.Find(id, &kind, &index)) << id;
  EXPECT_EQ(kind, "failure_mode") << id;
  return index;
}

inline int32_t TestIndex(const CompiledModel& m, const std::string& id) {
  std::string kind;
  int32_t index = -1;
  EXPECT_TRUE(m.Find(id, &kind, &index)) << id;
  if (kind == "algorithm") return m.num_sensors + index;
  EXPECT_EQ(kind, "sensor") << id;
  return index;
}

}  // namespace emaphm::design::testing
