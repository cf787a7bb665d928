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
  const auto found = m.Find(id);
  EXPECT_TRUE(found) << id;
  if (!found) return -1;
  EXPECT_EQ(found->kind, EntityKind::kFailureMode) << id;
  return found->index;
}

inline int32_t TestIndex(const CompiledModel& m, const std::string& id) {
  const auto found = m.Find(id);
  EXPECT_TRUE(found) << id;
  if (!found) return -1;
  if (found->kind == EntityKind::kAlgorithm) return m.num_sensors + found->index;
  EXPECT_EQ(found->kind, EntityKind::kSensor) << id;
  return found->index;
}

}  // namespace emaphm::design::testing
