// CompiledModel's accessors and the CSR builder; Compile() itself is in compile.cc.
#include "emaphm/design/compiled_model.h"

#include <algorithm>
#include <tuple>

namespace emaphm::design {

Csr Csr::FromPairs(int32_t rows, std::vector<std::pair<int32_t, int32_t>> pairs) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  Csr c;
  c.offsets.assign(static_cast<std::size_t>(rows) + 1, 0);
  c.cols.reserve(pairs.size());
  for (const auto& [r, col] : pairs) {
    ++c.offsets[static_cast<std::size_t>(r) + 1];
    c.cols.push_back(col);
  }
  for (int32_t r = 0; r < rows; ++r) c.offsets[r + 1] += c.offsets[r];
  return c;
}

Csr Csr::Transposed(int32_t cols_count) const {
  std::vector<std::pair<int32_t, int32_t>> pairs;
  pairs.reserve(cols.size());
  for (int32_t r = 0; r < rows(); ++r) {
    for (const int32_t* p = begin(r); p != end(r); ++p) pairs.emplace_back(*p, r);
  }
  return FromPairs(cols_count, std::move(pairs));
}

const std::string& CompiledModel::node_id(int32_t node) const {
  if (node < num_modes) return model.failure_modes[node].id;
  if (node < num_modes + num_symptoms) return model.symptoms[node - num_modes].id;
  return model.effects[node - num_modes - num_symptoms].id;
}

const std::string& CompiledModel::test_id(int32_t test) const {
  if (test < num_sensors) return model.sensors[test].id;
  return model.algorithms[test - num_sensors].id;
}

const std::string& CompiledModel::block_id(int32_t b) const {
  static const std::string kNone;
  return b >= 0 ? model.blocks[b].id : kNone;
}

std::optional<EntityRef> CompiledModel::Find(const std::string& id) const {
  std::optional<EntityRef> found;
  auto search = [&](const auto& list, EntityKind kind) {
    auto it = std::lower_bound(list.begin(), list.end(), id,
                               [](const auto& e, const std::string& v) { return e.id < v; });
    if (it == list.end() || it->id != id) return false;
    found = EntityRef{kind, static_cast<int32_t>(it - list.begin())};
    return true;
  };
  if (search(model.failure_modes, EntityKind::kFailureMode) ||
      search(model.symptoms, EntityKind::kSymptom) || search(model.effects, EntityKind::kEffect) ||
      search(model.blocks, EntityKind::kBlock) || search(model.sensors, EntityKind::kSensor) ||
      search(model.algorithms, EntityKind::kAlgorithm) ||
      search(model.maintenance, EntityKind::kTask)) {
    return found;
  }
  return std::nullopt;
}

CompiledModel CompileOrThrow(Model model) {
  Problems problems;
  CompiledModel cm = Compile(std::move(model), &problems);
  if (!problems.ok()) throw problems.errors.front();
  return cm;
}

CompiledModel LoadAndCompile(const std::string& path) {
  Problems problems;
  Model model = LoadModelFile(path, &problems);
  if (!problems.ok()) throw problems.errors.front();
  CompiledModel cm = Compile(std::move(model), &problems);
  if (!problems.ok()) throw problems.errors.front();
  return cm;
}

ModelCheck CheckModelFile(const std::string& path) {
  ModelCheck check;
  Problems& problems = check.problems;
  Model model = LoadModelFile(path, &problems);
  if (problems.ok()) {
    check.model = Compile(std::move(model), &problems);
  } else {
    Problems more;
    check.model = Compile(std::move(model), &more);
    for (auto& e : more.errors) problems.errors.push_back(std::move(e));
    for (auto& w : more.warnings) problems.warnings.push_back(std::move(w));
  }
  const auto& files = check.model.model.files;
  auto by_position = [&files](const InputError& a, const InputError& b) {
    auto file_rank = [&files](const std::string& f) {
      return std::find(files.begin(), files.end(), f) - files.begin();
    };
    return std::make_tuple(file_rank(a.mark().file), a.mark().line, a.mark().column) <
           std::make_tuple(file_rank(b.mark().file), b.mark().line, b.mark().column);
  };
  std::stable_sort(problems.errors.begin(), problems.errors.end(), by_position);
  std::stable_sort(problems.warnings.begin(), problems.warnings.end(), by_position);
  return check;
}

}  // namespace emaphm::design
