// `rotorstudy sample NAME --olh N [--seed S] [--augment]`: draws an optimal Latin hypercube in
// the study's design space, records it as a sample and enqueues its points at every condition.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command_table.h"
#include "cli/option_range.h"
#include "cli/study_support.h"
#include "cli/table_output.h"
#include "engine/core/errors.h"
#include "engine/core/seed.h"
#include "engine/sbo/doe/olh.h"
#include "store/study_store.h"

namespace rotorstudy::cli {
namespace {

struct SampleArgs {
  std::string study;
  int olh = 0;
  std::optional<std::uint64_t> seed;
  bool augment = false;
  int priority = 0;
  std::optional<int> iterations;  // default: OlhOptions' (60)
  bool json = false;
};

void Run(const GlobalOptions& options, const SampleArgs& args) {
  store::Connection db = OpenStore(options);
  const store::StudyRecord study = store::LoadStudy(db, args.study);
  const int ordinal = store::NextSampleOrdinal(db, study.id);
  const std::uint64_t seed = args.seed ? *args.seed : DeriveSeed(study.seed, "olh", ordinal);

  sbo::OlhOptions olh;
  if (args.iterations) olh.max_outer_iterations = *args.iterations;
  std::vector<DesignVector> sampled;  // the points an augmentation keeps
  if (args.augment) {
    sampled = store::SampledPoints(db, study.id);
    if (sampled.empty())
      throw InputError(fmt::format("study '{}' has no sample to augment", study.name));
    if (sampled.size() + static_cast<std::size_t>(args.olh) >
        static_cast<std::size_t>(sbo::kMaxOlhPoints)) {
      throw InputError(fmt::format(
          "--augment --olh {}: the study's samples hold {} points and an augmented design has at "
          "most {}",
          args.olh, sampled.size(), sbo::kMaxOlhPoints));
    }
  }
  sbo::OlhSummary summary;
  store::NewSample sample = DrawOlhSample(study.space, sampled, args.olh, seed, olh, &summary);
  const std::string generator = sample.generator;
  nlohmann::json settings = {{"p", olh.p},
                             {"max_outer_iterations", olh.max_outer_iterations},
                             {"outer_iterations_run", summary.outer_iterations},
                             {"augment", args.augment}};
  sample.settings_json = settings.dump();
  const auto [record, outcomes] =
      store::RecordSampleAndEnqueue(db, study, ordinal, sample, args.priority);
  int queued = 0, reused = 0, existing = 0;
  for (const auto& o : outcomes) {
    if (!o.created) {
      ++existing;
    } else if (o.cached) {
      ++reused;
    } else {
      ++queued;
    }
  }
  if (args.json) {
    std::cout << fmt::format(
        "{{\"sample_id\": {}, \"ordinal\": {}, \"generator\": {}, \"seed\": {}, \"points\": {}, "
        "\"phi_p\": {}, \"min_distance\": {}, \"queued\": {}, \"reused\": {}, \"existing\": {}}}\n",
        record.id, record.ordinal, JsonString(generator), seed, record.size,
        FormatExact(summary.phi_p), FormatExact(summary.min_distance), queued, reused, existing);
    return;
  }
  std::cout << fmt::format(
      "sample {} of study '{}': {} points ({}, seed {:#018x}, min distance {:.4g} in the unit "
      "cube); {} evaluations queued, {} reused from the cache, {} already in the study\n",
      record.ordinal, study.name, record.size, generator, seed, summary.min_distance, queued,
      reused, existing);
}

}  // namespace

void SetupSample(CLI::App& command, GlobalOptions& options) {
  auto args = std::make_shared<SampleArgs>();
  command.add_option("name", args->study, "study name")->required();
  command.add_option("--olh", args->olh, "number of points of the optimal Latin hypercube")
      ->required();
  command.add_option("--seed", args->seed,
                     "seed of this sample (default: derived from the study seed and the "
                     "sample's ordinal)");
  command.add_flag("--augment", args->augment,
                   "add the points to the study's existing samples without moving them");
  command.add_option("--priority", args->priority, "queue priority (higher runs first)");
  command.add_option("--iterations", args->iterations,
                     "outer iterations of the ESE optimizer (default 60)");
  command.add_flag("--json", args->json, "JSON output");
  SetRanges(command, {{"--olh", IntegerIn(1, sbo::kMaxOlhPoints, "points")},
                      {"--seed", SeedValue()},
                      {"--priority", IntegerIn(-kMaxPriority, kMaxPriority)},
                      {"--iterations", IntegerIn(1, 10000)}});
  command.callback([&options, args] { Run(options, *args); });
}

}  // namespace rotorstudy::cli
