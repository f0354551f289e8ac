// `rotorstudy sample NAME --olh N [--seed S] [--augment]`: draws an optimal Latin hypercube in
// the study's design space, records it as a sample and enqueues its points at every condition.
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command_table.h"
#include "cli/option_range.h"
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
  const int d = static_cast<int>(study.space.dimension());

  sbo::OlhOptions olh;
  if (args.iterations) olh.max_outer_iterations = *args.iterations;
  sbo::OlhDesign design;
  std::string generator = "olh-ese";
  if (args.augment) {
    const std::vector<DesignVector> existing = store::SampledPoints(db, study.id);
    if (existing.empty())
      throw InputError(fmt::format("study '{}' has no sample to augment", study.name));
    if (existing.size() + static_cast<std::size_t>(args.olh) >
        static_cast<std::size_t>(sbo::kMaxOlhPoints)) {
      throw InputError(fmt::format(
          "--augment --olh {}: the study's samples hold {} points and an augmented design has at "
          "most {}",
          args.olh, existing.size(), sbo::kMaxOlhPoints));
    }
    Eigen::MatrixXd unit(static_cast<Eigen::Index>(existing.size()), d);
    for (std::size_t i = 0; i < existing.size(); ++i) {
      const std::vector<double> u = study.space.ToUnit(existing[i]);
      for (int j = 0; j < d; ++j)
        unit(static_cast<Eigen::Index>(i), j) = std::clamp(u[j], 0.0, 1.0);
    }
    design = sbo::AugmentLatinHypercube(unit, args.olh, seed, olh);
    design.points = design.points.bottomRows(args.olh).eval();
    generator = "olh-ese-augment";
  } else {
    design = sbo::OptimalLatinHypercube(args.olh, d, seed, olh);
  }
  store::NewSample sample;
  sample.generator = generator;
  sample.seed = seed;
  sample.phi_p = design.summary.phi_p;
  sample.min_distance = design.summary.min_distance;
  nlohmann::json settings = {{"p", olh.p},
                             {"max_outer_iterations", olh.max_outer_iterations},
                             {"outer_iterations_run", design.summary.outer_iterations},
                             {"augment", args.augment}};
  sample.settings_json = settings.dump();
  for (Eigen::Index i = 0; i < design.points.rows(); ++i) {
    std::vector<double> u(static_cast<std::size_t>(d));
    for (int j = 0; j < d; ++j) u[static_cast<std::size_t>(j)] = design.points(i, j);
    sample.points.push_back(study.space.FromUnit(u));
  }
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
        FormatExact(design.summary.phi_p), FormatExact(design.summary.min_distance), queued, reused,
        existing);
    return;
  }
  std::cout << fmt::format(
      "sample {} of study '{}': {} points ({}, seed {:#018x}, min distance {:.4g} in the unit "
      "cube); {} evaluations queued, {} reused from the cache, {} already in the study\n",
      record.ordinal, study.name, record.size, generator, seed, design.summary.min_distance, queued,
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
