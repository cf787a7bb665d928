// Signatures (bitset dynamic programming over the condensed causal graph) and the
// diagnosability analysis (ambiguity groups by hashing signatures, isolation fractions, split
// suggestions).
#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>

#include "emaphm/design/analyses.h"

namespace emaphm::design {

namespace {

/// Strongly connected components of the event sub-graph (nodes >= first), iterative Tarjan.
/// Components are returned in reverse topological order (every edge leaves a component for one
/// listed earlier), which is the order the signature recursion needs.
std::vector<std::vector<int32_t>> EventSccs(const CompiledModel& m, std::vector<int32_t>* comp) {
  const int32_t first = m.num_modes;
  const int32_t nv = m.num_nodes();
  std::vector<int32_t> index(nv, -1), low(nv, 0);
  std::vector<uint8_t> on_stack(nv, 0);
  std::vector<int32_t> stack;
  std::vector<std::pair<int32_t, int32_t>> call;  // (node, next edge offset)
  std::vector<std::vector<int32_t>> out;
  comp->assign(nv, -1);
  int32_t counter = 0;
  for (int32_t s = first; s < nv; ++s) {
    if (index[s] >= 0) continue;
    call.emplace_back(s, m.causal_out.offsets[s]);
    index[s] = low[s] = counter++;
    stack.push_back(s);
    on_stack[s] = 1;
    while (!call.empty()) {
      auto& [v, e] = call.back();
      if (e < m.causal_out.offsets[v + 1]) {
        const int32_t w = m.causal_out.cols[e++];
        if (w < first) continue;
        if (index[w] < 0) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          call.emplace_back(w, m.causal_out.offsets[w]);
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const int32_t vv = v;
      call.pop_back();
      if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[vv]);
      if (low[vv] == index[vv]) {
        std::vector<int32_t> c;
        int32_t w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          (*comp)[w] = static_cast<int32_t>(out.size());
          c.push_back(w);
        } while (w != vv);
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

inline void OrInto(uint64_t* dst, const uint64_t* src, int32_t words) {
  for (int32_t w = 0; w < words; ++w) dst[w] |= src[w];
}

uint64_t HashWords(const uint64_t* p, int32_t words) {
  uint64_t h = 0x9E3779B97F4A7C15ULL;
  for (int32_t w = 0; w < words; ++w) {
    h ^= p[w] + 0x9E3779B97F4A7C15ULL + (h << 6) + (h >> 2);
    h *= 0xBF58476D1CE4E5B9ULL;
  }
  return h;
}

}  // namespace

Signatures ComputeSignatures(const CompiledModel& m) {
  const int32_t nt = m.num_tests();
  const int32_t nm = m.num_modes;
  std::vector<int32_t> comp;
  const auto sccs = EventSccs(m, &comp);
  BitMatrix esig(static_cast<int32_t>(sccs.size()), nt);
  const int32_t words = esig.words;
  for (std::size_t c = 0; c < sccs.size(); ++c) {
    uint64_t* row = esig.row(static_cast<int32_t>(c));
    for (int32_t v : sccs[c]) {
      for (const int32_t* p = m.node_tests.begin(v); p != m.node_tests.end(v); ++p) {
        row[*p >> 6] |= uint64_t{1} << (*p & 63);
      }
      for (const int32_t* p = m.causal_out.begin(v); p != m.causal_out.end(v); ++p) {
        if (comp[*p] != static_cast<int32_t>(c)) OrInto(row, esig.row(comp[*p]), words);
      }
    }
  }
  Signatures s{BitMatrix(nm, nt), BitMatrix(nm, nt)};
  for (int32_t i = 0; i < nm; ++i) {
    uint64_t* row = s.local.row(i);
    for (const int32_t* p = m.node_tests.begin(i); p != m.node_tests.end(i); ++p) {
      row[*p >> 6] |= uint64_t{1} << (*p & 63);
    }
    for (const int32_t* p = m.causal_out.begin(i); p != m.causal_out.end(i); ++p) {
      if (*p >= nm) OrInto(row, esig.row(comp[*p]), words);
    }
  }
  s.full.bits = s.local.bits;
  for (auto it = m.mode_topo.rbegin(); it != m.mode_topo.rend(); ++it) {
    uint64_t* row = s.full.row(*it);
    for (const int32_t* p = m.mode_children.begin(*it); p != m.mode_children.end(*it); ++p) {
      OrInto(row, s.full.row(*p), words);
    }
  }
  return s;
}

std::vector<uint64_t> EffectiveTestMask(const CompiledModel& m, const std::vector<uint8_t>& fitted,
                                        bool sensors_as_tests) {
  const int32_t nt = m.num_tests();
  std::vector<uint64_t> mask(static_cast<std::size_t>((nt + 63) / 64), 0);
  auto is_fitted = [&](int32_t t) { return fitted.empty() || fitted[t] != 0; };
  for (int32_t s = 0; s < m.num_sensors; ++s) {
    if (sensors_as_tests && is_fitted(s)) mask[s >> 6] |= uint64_t{1} << (s & 63);
  }
  for (int32_t a = 0; a < m.num_algorithms; ++a) {
    const int32_t t = m.num_sensors + a;
    bool ok = is_fitted(t);
    for (const int32_t* p = m.algorithm_sensors.begin(a); ok && p != m.algorithm_sensors.end(a);
         ++p) {
      ok = is_fitted(*p);
    }
    if (ok) mask[t >> 6] |= uint64_t{1} << (t & 63);
  }
  return mask;
}

bool DiagnosabilityOptions::IsValid(const CompiledModel& model, std::string* error) const {
  if (!fitted.empty() && static_cast<int32_t>(fitted.size()) != model.num_tests()) {
    *error = fmt::format("fitted has {} entries, the model has {} tests", fitted.size(),
                         model.num_tests());
    return false;
  }
  if (split_search_budget < 0) {
    *error = "split_search_budget must be >= 0";
    return false;
  }
  return true;
}

namespace {

/// Full signatures masked with the effective tests, one row of `words` per mode.
struct MaskedSignatures {
  int32_t words = 0;
  std::vector<uint64_t> bits;
  [[nodiscard]] const uint64_t* row(int32_t i) const {
    return bits.data() + static_cast<std::size_t>(i) * words;
  }
};

/// Ambiguity groups: modes with equal masked signatures, grouped by hash (collisions resolved
/// by comparing the words); modes with an empty signature are undetected.
void GroupModes(const MaskedSignatures& sig, int32_t nm, DiagnosabilityResult* r) {
  const int32_t words = sig.words;
  r->mode_group.assign(nm, -1);
  std::unordered_map<uint64_t, std::vector<int32_t>> buckets;  // hash -> group indices
  buckets.reserve(static_cast<std::size_t>(nm) * 2);
  for (int32_t i = 0; i < nm; ++i) {
    const uint64_t* s = sig.row(i);
    bool any = false;
    for (int32_t w = 0; w < words; ++w) any |= s[w] != 0;
    if (!any) {
      r->undetected.push_back(i);
      continue;
    }
    auto& bucket = buckets[HashWords(s, words)];
    int32_t g = -1;
    for (int32_t cand : bucket) {
      if (std::equal(s, s + words, sig.row(r->groups[cand].modes.front()))) {
        g = cand;
        break;
      }
    }
    if (g < 0) {
      g = static_cast<int32_t>(r->groups.size());
      r->groups.emplace_back();
      bucket.push_back(g);
    }
    r->groups[g].modes.push_back(i);
    r->mode_group[i] = g;
  }
}

/// Each group's shared signature, rate weight and number of distinct LRUs.
void GroupAttributes(const CompiledModel& m, const MaskedSignatures& sig, DiagnosabilityResult* r) {
  std::vector<int32_t> lru_stamp(m.num_blocks(), -1);
  for (std::size_t g = 0; g < r->groups.size(); ++g) {
    AmbiguityGroup& grp = r->groups[g];
    const uint64_t* s = sig.row(grp.modes.front());
    for (int32_t w = 0; w < sig.words; ++w) {
      for (uint64_t x = s[w]; x; x &= x - 1) grp.tests.push_back(w * 64 + std::countr_zero(x));
    }
    for (int32_t i : grp.modes) {
      grp.weight += m.mode_weight[i];
      const int32_t b = m.mode_block[i];
      const int32_t lru = b >= 0 ? m.block_lru[b] : -1;
      if (lru >= 0 && lru_stamp[lru] != static_cast<int32_t>(g)) {
        lru_stamp[lru] = static_cast<int32_t>(g);
        ++grp.lru_count;
      }
    }
  }
}

/// Detection and isolation fractions, plain and rate-weighted.
void Fractions(const CompiledModel& m, const MaskedSignatures& sig, DiagnosabilityResult* r) {
  const int32_t nm = m.num_modes;
  double detected = 0, detected_w = 0, expected_w = 0;
  std::array<double, 3> iso_m{}, iso_mw{}, iso_l{}, iso_lw{};
  for (int32_t i = 0; i < nm; ++i) {
    const int32_t g = r->mode_group[i];
    if (g < 0) continue;
    const double w = m.mode_weight[i];
    detected += 1;
    detected_w += w;
    double miss = 1.0;
    const uint64_t* s = sig.row(i);
    for (int32_t ww = 0; ww < sig.words; ++ww) {
      for (uint64_t x = s[ww]; x; x &= x - 1)
        miss *= 1.0 - m.test_pd[ww * 64 + std::countr_zero(x)];
    }
    expected_w += w * (1.0 - miss);
    const std::size_t size = r->groups[g].modes.size();
    const int32_t lrus = r->groups[g].lru_count;
    for (std::size_t k = 0; k < 3; ++k) {
      if (size <= k + 1) {
        iso_m[k] += 1;
        iso_mw[k] += w;
      }
      if (lrus <= static_cast<int32_t>(k) + 1) {
        iso_l[k] += 1;
        iso_lw[k] += w;
      }
    }
  }
  const double n = nm > 0 ? static_cast<double>(nm) : 1.0;
  r->detection = detected / n;
  r->detection_weighted = detected_w;
  r->detection_expected_weighted = expected_w;
  for (std::size_t k = 0; k < 3; ++k) {
    r->isolation_mode[k] = iso_m[k] / n;
    r->isolation_mode_weighted[k] = iso_mw[k];
    r->isolation_lru[k] = iso_l[k] / n;
    r->isolation_lru_weighted[k] = iso_lw[k];
  }
}

/// Rank of a split location: symptoms first, then effects, then failure modes.
int KindRank(const CompiledModel& m, int32_t v) {
  switch (m.kind(v)) {
    case NodeKind::kSymptom:
      return 0;
    case NodeKind::kEffect:
      return 1;
    case NodeKind::kFailureMode:
      return 2;
  }
  return 3;
}

/// Split suggestions: for each group with >= 2 members, count for every causal node how many
/// members reach it (forward BFS per member); the best new test location maximises
/// min(count, size - count), preferring symptoms, then effects, then failure modes.
void SuggestSplits(const CompiledModel& m, int64_t budget, DiagnosabilityResult* r) {
  const int32_t nv = m.num_nodes();
  std::vector<int32_t> visit_stamp(nv, -1), count(nv, 0), queue;
  std::vector<int32_t> touched;
  int32_t stamp = 0;
  for (AmbiguityGroup& grp : r->groups) {
    const int32_t k = static_cast<int32_t>(grp.modes.size());
    if (k < 2) continue;
    if (budget <= 0) {
      r->split_search_truncated = true;
      break;
    }
    touched.clear();
    for (int32_t member : grp.modes) {
      ++stamp;
      queue.assign(1, member);
      visit_stamp[member] = stamp;
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const int32_t u = queue[q];
        if (count[u]++ == 0) touched.push_back(u);
        for (const int32_t* p = m.causal_out.begin(u); p != m.causal_out.end(u); ++p) {
          if (visit_stamp[*p] != stamp) {
            visit_stamp[*p] = stamp;
            queue.push_back(*p);
          }
        }
      }
      budget -= static_cast<int64_t>(queue.size());
    }
    int32_t best = -1, best_split = 0;
    for (int32_t v : touched) {
      const int32_t c = count[v];
      const int32_t split = std::min(c, k - c);
      if (split <= 0) continue;
      if (best < 0 || split > best_split ||
          (split == best_split &&
           std::pair(KindRank(m, v), v) < std::pair(KindRank(m, best), best))) {
        best = v;
        best_split = split;
      }
    }
    if (best >= 0) {
      grp.split_node = best;
      grp.split_count = count[best];
    }
    for (int32_t v : touched) count[v] = 0;
  }
}

}  // namespace

DiagnosabilityResult AnalyzeDiagnosability(const CompiledModel& m,
                                           const DiagnosabilityOptions& options) {
  std::string error;
  EMAPHM_CHECK(options.IsValid(m, &error), error);
  DiagnosabilityResult r;
  r.signatures = ComputeSignatures(m);
  r.mask = EffectiveTestMask(m, options.fitted, options.sensors_as_tests);
  for (uint64_t w : r.mask) r.tests_used += std::popcount(w);
  const int32_t nm = m.num_modes;
  MaskedSignatures sig;
  sig.words = r.signatures.full.words;
  sig.bits.resize(static_cast<std::size_t>(nm) * sig.words);
  for (int32_t i = 0; i < nm; ++i) {
    const uint64_t* src = r.signatures.full.row(i);
    for (int32_t w = 0; w < sig.words; ++w) sig.bits[i * sig.words + w] = src[w] & r.mask[w];
  }
  GroupModes(sig, nm, &r);
  GroupAttributes(m, sig, &r);
  Fractions(m, sig, &r);
  if (options.suggest_splits) SuggestSplits(m, options.split_search_budget, &r);
  return r;
}

}  // namespace emaphm::design
