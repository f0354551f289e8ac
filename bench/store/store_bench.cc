// Store and queue speed (issue 2 and 20 targets): claim + write-back throughput with 1, 2, 4 and 8
// worker processes on one file and on PostgreSQL; per-evaluation store overhead at 10^3 and 10^5
// stored evaluations; v_best and CSV export at 10^5 evaluations. Results: docs/performance.md.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "app/claim_batch_size.h"
#include "engine/core/seed.h"
#include "engine/problem/command/command_evaluator.h"
#include "store/query.h"
#include "store/queue.h"
#include "store/schema.h"
#include "store/study_store.h"
#include "tests/support/postgres_cluster.h"

namespace rotorstudy::store {
namespace {

std::string ScratchPath(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "rotorstudy-bench";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
  return path.string();
}

StudyDefinition BenchStudy() {
  StudyDefinition d;
  d.name = "bench";
  d.kind = "benchmark";
  d.seed = 1;
  d.spec_text =
      "[study]\nname = \"bench\"\nseed = 1\n[problem]\nkind = \"benchmark\"\nfunction = "
      "\"hartmann6\"\n";
  d.evaluator_identity = "benchmark:hartmann6:v1";
  std::vector<DesignVariable> vars;
  for (int i = 1; i <= 6; ++i) vars.push_back({fmt::format("x{}", i), 0.0, 1.0, "-", ""});
  d.space = DesignSpace(vars);
  d.outputs = {{{"f", "-", ""}, "objective"}};
  d.conditions = {Condition{}};
  return d;
}

// The PostgreSQL database of the PostgreSQL benchmarks: ROTORSTUDY_BENCH_POSTGRES (a libpq URI;
// its schema `main` is dropped and made again for each run) or else a database of a cluster that
// the benchmark starts as the cluster tests do (tests/support/postgres_cluster.h: initdb and
// pg_ctl on a Unix socket in a temporary directory), with PostgreSQL's default durability: fsync
// and synchronous_commit on.
std::string PostgresLocation() {
  const char* uri = std::getenv("ROTORSTUDY_BENCH_POSTGRES");
  if (uri != nullptr && *uri != '\0') return uri;
  static const std::string database = testing::PostgresCluster::Durable().NewDatabase();
  return database;
}

// A database with `queued` queued evaluations and `done` finished ones: a scratch file, or with
// `postgres` the ROTORSTUDY_BENCH_POSTGRES database (done must be 0 there).
std::string MakeDatabase(const std::string& name, long long done, long long queued,
                         bool postgres = false) {
  const std::string path = postgres ? PostgresLocation() : ScratchPath(name);
  if (postgres) Connection::Open(path).Exec("DROP SCHEMA IF EXISTS main CASCADE");
  Connection db = Connection::Open(path);
  EnsureCurrentSchema(db);
  CreateStudy(db, BenchStudy());
  const StudyRecord study = LoadStudy(db, "bench");
  Rng rng(7);
  auto points = [&](long long n) {
    std::vector<DesignVector> out;
    out.reserve(static_cast<std::size_t>(n));
    for (long long i = 0; i < n; ++i) {
      std::vector<double> x(6);
      for (double& v : x) v = rng.Uniform01();
      out.push_back(study.space.MakeVector(x));
    }
    return out;
  };
  if (postgres) done = 0;
  Enqueue(db, study, points(done), {});
  // Finish them in bulk, as real write-backs would have (results with typed f).
  db.Exec(
      "BEGIN; INSERT INTO result (result_id, point_id, status, wall_time_s, engine_version, "
      "build, evaluator_identity, fidelity, worker, host, evaluation_id, created_at, f) SELECT "
      "evaluation_id, point_id, 'ok', 0.0, '0', 'bench', 'benchmark:hartmann6:v1', 'default', "
      "'bench', 'bench', evaluation_id, 0.0, -abs(sin(evaluation_id)) FROM evaluation;"
      "UPDATE evaluation SET status = 2, attempts = 1, finished_at = 0.0, result_id = "
      "evaluation_id; COMMIT;");
  Enqueue(db, study, points(queued), {});
  if (!postgres) db.Exec("PRAGMA wal_checkpoint(TRUNCATE)");
  return path;
}

// One claimer: claim + write-back until the queue is empty; returns evaluations done. As the
// worker loop (app/worker_loop.cc) steps: a batch of claims (sized by app/claim_batch_size.h from
// the evaluations' time), their write-backs and the next batch's claims in one commit.
long long DrainQueue(const std::string& path, int index) {
  Connection db = Connection::Open(path);
  ClaimRequest request;
  request.worker = fmt::format("bench{}", index);
  request.host = "bench";
  long long n = 0;
  const Provenance provenance{"benchmark:hartmann6:v1", "default", 0.0};
  int batch_size = 1;
  std::vector<Claim> batch = ClaimBatch(db, request, batch_size);
  std::vector<Claim> held;
  while (!batch.empty()) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<FinishedClaim> finished;
    for (const Claim& claim : batch) {
      FinishedClaim f;
      f.claim = claim;
      f.result = EvaluationResult::Ok({{"f", claim.x[0]}});
      f.provenance = provenance;
      finished.push_back(std::move(f));
    }
    const double evaluation_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
        static_cast<double>(batch.size());
    batch_size = app::NextClaimBatchSize(batch_size, evaluation_s, request.lease_s);
    held = batch;
    n += static_cast<long long>(batch.size());
    batch = WriteBackBatchAndClaim(db, finished, request, batch_size, held).next;
  }
  return n;
}

// Claim + write-back throughput of `workers` processes draining 4000 evaluations.
// (range(1) = 1: on PostgreSQL (PostgresLocation) instead of a file.)
void BM_ClaimWriteBackThroughput(benchmark::State& state) {
  const int workers = static_cast<int>(state.range(0));
  const bool postgres = state.range(1) == 1;
  constexpr long long kEvaluations = 4000;
  long long total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const std::string path =
        MakeDatabase(fmt::format("throughput{}.db", workers), 0, kEvaluations, postgres);
    state.ResumeTiming();
    std::vector<pid_t> children;
    for (int i = 0; i < workers; ++i) {
      const pid_t pid = fork();
      if (pid == 0) {
        try {
          DrainQueue(path, i);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "worker %d: %s\n", i, e.what());
          _exit(1);
        }
        _exit(0);
      }
      children.push_back(pid);
    }
    for (pid_t pid : children) {
      int status = 0;
      waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) state.SkipWithError("a worker failed");
    }
    total += kEvaluations;
  }
  state.SetItemsProcessed(total);
  state.counters["workers"] = workers;
}
BENCHMARK(BM_ClaimWriteBackThroughput)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({4, 0})
    ->Args({8, 0})
    ->Args({1, 1})
    ->Args({4, 1})
    ->Args({8, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

// Store overhead of one evaluation (claim + write-back, one process) with `stored` evaluations
// already in the database.
void BM_StoreOverheadPerEvaluation(benchmark::State& state) {
  const long long stored = state.range(0);
  constexpr long long kQueued = 20000;
  const std::string path = MakeDatabase(fmt::format("overhead{}.db", stored), stored, kQueued);
  Connection db = Connection::Open(path);
  ClaimRequest request{std::nullopt, "bench", "bench", 60.0};
  const Provenance provenance{"benchmark:hartmann6:v1", "default", 0.0};
  for (auto _ : state) {
    auto claim = ClaimNext(db, request);
    if (!claim) {
      state.SkipWithError("queue ran dry");
      break;
    }
    WriteBack(db, *claim, EvaluationResult::Ok({{"f", claim->x[0]}}), provenance);
  }
  state.counters["stored"] = static_cast<double>(stored);
}
BENCHMARK(BM_StoreOverheadPerEvaluation)
    ->Arg(1000)
    ->Arg(100000)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(5000);

std::string& LargeDatabase() {
  static std::string path = MakeDatabase("large.db", 100000, 10);
  return path;
}

void BM_BestQueryAt1e5(benchmark::State& state) {
  Connection db = OpenReadOnlyForQuery(LargeDatabase(), "bench");
  for (auto _ : state) {
    double best = 0;
    RunQuery(db, "SELECT value FROM v_best",
             [&](const auto&, const auto& row) { best = row[0].real; });
    benchmark::DoNotOptimize(best);
  }
}
BENCHMARK(BM_BestQueryAt1e5)->Unit(benchmark::kMillisecond);

void BM_GlobalBestViewAt1e5(benchmark::State& state) {
  Connection db = Connection::Open(LargeDatabase());
  for (auto _ : state) {
    Statement best = db.Prepare("SELECT value FROM v_best WHERE study = 'bench'");
    best.Step();
    benchmark::DoNotOptimize(best.Double(0));
  }
}
BENCHMARK(BM_GlobalBestViewAt1e5)->Unit(benchmark::kMillisecond);

// The whole `rotorstudy export NAME --csv FILE` command, process start included.
void BM_CsvExportAt1e5(benchmark::State& state) {
  const std::string out = ScratchPath("export.csv");
  for (auto _ : state) {
    const auto run = problem::RunProcess(
        {ROTORSTUDY_BINARY, "--db", LargeDatabase(), "--quiet", "export", "bench", "--csv", out},
        std::filesystem::temp_directory_path().string(), "", 600, nullptr, 1 << 20);
    if (run.exit_code != 0) state.SkipWithError(run.err.c_str());
  }
  state.counters["rows"] = 100010;
}
BENCHMARK(BM_CsvExportAt1e5)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
}  // namespace rotorstudy::store

BENCHMARK_MAIN();
