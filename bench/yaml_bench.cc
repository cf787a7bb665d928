// Loading the 3.5 MB synthetic design model (`emaphm design synth --failure-modes 10000
// --seed 1`, 378,000 YAML events): core's reader (libyaml events into a flat tree with a
// position on every node) side by side with the parsers it was chosen against. Figures and
// the reasons for the choice: BENCHMARKS.md, "Model loading".
//
//   ninja -C build yaml_bench && build/bench/yaml_bench
#include <benchmark/benchmark.h>

#include <string>

#include "emaphm/core/yaml.h"
#include "emaphm/design/model.h"
#include "emaphm/design/synth.h"

#ifdef EMAPHM_BENCH_LIBYAML
#include <yaml.h>
#endif
#ifdef EMAPHM_BENCH_LIBFYAML
#include <libfyaml.h>
#endif
#ifdef EMAPHM_BENCH_YAML_CPP
#include <yaml-cpp/yaml.h>
#endif

namespace {

using namespace emaphm;

const std::string& SynthYaml() {
  static const std::string text = design::ModelToYaml(design::SynthesizeModel({}));
  return text;
}

void SetBytes(benchmark::State& state) {
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(SynthYaml().size()));
}

/// What `design analyze` pays before analysing: YAML text to a design::Model.
void BM_CoreLoadModel(benchmark::State& state) {
  for (auto _ : state) {
    design::Problems problems;
    benchmark::DoNotOptimize(design::LoadModelString(SynthYaml(), "synth.yaml", &problems));
  }
  SetBytes(state);
}
BENCHMARK(BM_CoreLoadModel)->Unit(benchmark::kMillisecond);

/// core's yaml::Document: libyaml events into the flat tree (positions translated).
void BM_CoreDocument(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(yaml::Document::Parse(SynthYaml(), "synth.yaml"));
  SetBytes(state);
}
BENCHMARK(BM_CoreDocument)->Unit(benchmark::kMillisecond);

#ifdef EMAPHM_BENCH_LIBYAML
/// libyaml's event parser alone (every event pulled and freed, nothing kept).
void BM_LibyamlEvents(benchmark::State& state) {
  const std::string& text = SynthYaml();
  int64_t events = 0;
  for (auto _ : state) {
    yaml_parser_t parser;
    yaml_parser_initialize(&parser);
    yaml_parser_set_input_string(&parser, reinterpret_cast<const unsigned char*>(text.data()),
                                 text.size());
    events = 0;
    for (bool done = false; !done; ++events) {
      yaml_event_t event;
      if (yaml_parser_parse(&parser, &event) == 0) {
        state.SkipWithError("libyaml error");
        break;
      }
      done = event.type == YAML_STREAM_END_EVENT;
      yaml_event_delete(&event);
    }
    yaml_parser_delete(&parser);
  }
  state.counters["events"] = static_cast<double>(events);
  SetBytes(state);
}
BENCHMARK(BM_LibyamlEvents)->Unit(benchmark::kMillisecond);
#endif

#ifdef EMAPHM_BENCH_LIBFYAML
/// libfyaml's event parser alone.
void BM_LibfyamlEvents(benchmark::State& state) {
  const std::string& text = SynthYaml();
  int64_t events = 0;
  for (auto _ : state) {
    fy_parse_cfg cfg{};
    cfg.flags = FYPCF_QUIET;
    fy_parser* parser = fy_parser_create(&cfg);
    fy_parser_set_string(parser, text.data(), text.size());
    events = 0;
    while (fy_event* event = fy_parser_parse(parser)) {
      ++events;
      fy_parser_event_free(parser, event);
    }
    if (fy_parser_get_stream_error(parser)) state.SkipWithError("libfyaml error");
    fy_parser_destroy(parser);
  }
  state.counters["events"] = static_cast<double>(events);
  SetBytes(state);
}
BENCHMARK(BM_LibfyamlEvents)->Unit(benchmark::kMillisecond);

/// libfyaml's own document tree (it keeps a mark per node too).
void BM_LibfyamlDocument(benchmark::State& state) {
  const std::string& text = SynthYaml();
  for (auto _ : state) {
    fy_parse_cfg cfg{};
    cfg.flags = FYPCF_QUIET;
    fy_document* doc = fy_document_build_from_string(&cfg, text.data(), text.size());
    if (doc == nullptr) state.SkipWithError("libfyaml error");
    fy_document_destroy(doc);
  }
  SetBytes(state);
}
BENCHMARK(BM_LibfyamlDocument)->Unit(benchmark::kMillisecond);
#endif

#ifdef EMAPHM_BENCH_YAML_CPP
/// yaml-cpp's YAML::Load, the tree core's reader wrapped before.
void BM_YamlCppLoad(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(YAML::Load(SynthYaml()));
  SetBytes(state);
}
BENCHMARK(BM_YamlCppLoad)->Unit(benchmark::kMillisecond);
#endif

}  // namespace

BENCHMARK_MAIN();
