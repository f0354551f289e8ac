// The command table; `rotorstudy --help` lists it in this order.
#include "cli/command_table.h"

namespace rotorstudy::cli {

const std::vector<CommandEntry>& CommandTable() {
  static const std::vector<CommandEntry> kCommands = {
      {"study", "create, list and show studies", SetupStudy},
      {"sample", "draw an optimal Latin hypercube sample and enqueue its points", SetupSample},
      {"enqueue", "enqueue design points or named designs", SetupEnqueue},
      {"worker", "claim and run queued evaluations", SetupWorker},
      {"status", "counts by status, rate, ETA and failures of a study", SetupStatus},
      {"query", "run read-only SQL against a study's views", SetupQuery},
      {"export", "write a study's evaluations as CSV or JSON", SetupExport},
      {"cancel", "cancel a study's queued evaluations", SetupCancel},
      {"retry", "requeue a study's failed and cancelled evaluations", SetupRetry},
      {"ego", "efficient global optimization: run, resume, status", SetupEgo},
      {"pareto", "the Pareto set of a study's evaluations, with hypervolume and a plot",
       SetupPareto},
      {"eval", "run one evaluation from a spec, or a stored one again", SetupEval},
      {"verify", "evaluate a study's best designs at another fidelity and compare", SetupVerify},
      {"hhc", "higher-harmonic flap control: run one controlled evaluation", SetupHhc},
      {"active", "active/passive studies: HHC on a study's passive optimum at each W_alpha",
       SetupActive},
      {"blade", "blade analyses: modes and fan plot, hover stability and root locus", SetupBlade},
      {"db", "database maintenance (upgrade, backup, copy)", SetupDb},
      {"slurm", "write an sbatch job-array script of workers for a study", SetupSlurm},
      {"fit", "fit a surrogate of a response and record it with its errors", SetupFit},
      {"fits", "list a study's surrogate fits and their errors", SetupFits},
      {"predict", "predict with a stored fit at the points of a CSV file", SetupPredict},
      {"optimize", "one-shot optimization of fitted surrogates; enqueue the optima", SetupOptimize},
      {"gsa", "Sobol' sensitivity indices of a fit; eliminate and refit", SetupGsa},
      {"report", "a study's self-contained HTML report (plots, tables, brushing)", SetupReport},
  };
  return kCommands;
}

}  // namespace rotorstudy::cli
