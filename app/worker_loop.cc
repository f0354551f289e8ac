// The worker loop; see worker_loop.h and README "Running workers".
#include "app/worker_loop.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "app/claim_batch_size.h"
#include "app/open_store.h"
#include "app/periodic_task.h"
#include "app/study_support.h"
#include "engine/core/errors.h"
#include "engine/core/option_check.h"
#include "store/ego_driver_store.h"
#include "store/queue.h"
#include "store/queue_status.h"
#include "store/schema.h"
#include "store/study_store.h"

namespace rotorstudy::app {

std::atomic<int> g_stop_level{0};
std::atomic<int> g_stop_signal{0};

namespace {

// The evaluator's cancel flag: set by a second stop signal (for good) or by the heartbeat when
// the running evaluation was cancelled (`cancel --running`; reset before the next one).
std::atomic<bool> g_cancel{false};
std::vector<pid_t> g_children;  // written before handlers can see it, read in the handler

void OnStopSignal(int signal_number) {
  int none = 0;
  g_stop_signal.compare_exchange_strong(none, signal_number);
  const int level = g_stop_level.load() + 1;
  g_stop_level.store(level > 2 ? 2 : level);
  if (level >= 2) g_cancel.store(true);
  for (pid_t child : g_children) kill(child, signal_number);
}

void InstallSignalHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

// The heartbeat's and the progress reporter's own connections: the file was checked by the claimer
// (OpenStore), and if it has gone since, nothing may create an empty one in its place.
store::Connection OpenExisting(const std::string& db_path) {
  store::ConnectionOptions existing;
  existing.create = false;
  return store::Connection::Open(db_path, existing);
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Renews the current claim's lease every lease/3 on its own connection while Evaluate runs, and
// raises *cancel when the evaluation turns out to be cancelled, so that the program stops.
class Heartbeat {
 public:
  Heartbeat(const std::string& db_path, double lease_s, std::atomic<bool>* cancel)
      : db_(OpenExisting(db_path)),
        lease_s_(lease_s),
        cancel_(cancel),
        thread_([this] { Loop(); }) {}
  ~Heartbeat() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      quit_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void Start(const store::Claim& claim) {
    std::lock_guard<std::mutex> lock(mutex_);
    claim_ = claim;
    lost_ = false;
  }
  // Stops renewing; returns false if a renewal found the claim no longer ours.
  bool Stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    claim_.reset();
    return !lost_;
  }

 private:
  void Loop() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!quit_) {
      wake_.wait_for(lock, std::chrono::duration<double>(lease_s_ / 3.0));
      if (quit_ || !claim_) continue;
      try {
        switch (store::RenewClaim(db_, *claim_, lease_s_)) {
          case store::LeaseRenewal::kRenewed:
            break;
          case store::LeaseRenewal::kCancelled:
            cancel_->store(true);
            lost_ = true;
            break;
          case store::LeaseRenewal::kLost:
            lost_ = true;
            break;
        }
      } catch (const std::exception& e) {
        // A failed renewal is not fatal: the lease may still be valid at the next one.
        std::fprintf(stderr, "rotorstudy: worker: lease renewal failed: %s\n", e.what());
      }
    }
  }

  store::Connection db_;
  double lease_s_;
  std::atomic<bool>* cancel_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<store::Claim> claim_;
  bool lost_ = false;
  bool quit_ = false;
  std::thread thread_;
};

struct StudyEntry {
  store::StudyRecord record;
  std::optional<problem::ResolvedStudy> resolved;
  std::string error;  // why this worker cannot evaluate the study
};

StudyEntry& EvaluatorFor(std::map<std::int64_t, StudyEntry>& cache, store::Connection& db,
                         std::int64_t study_id) {
  auto it = cache.find(study_id);
  if (it != cache.end()) return it->second;
  StudyEntry entry;
  entry.record = store::LoadStudyById(db, study_id);
  try {
    entry.resolved = ResolveStoredStudy(entry.record);
    const std::string identity = entry.resolved->evaluator->Identity();
    if (identity != entry.record.evaluator_identity) {
      entry.error = fmt::format(
          "this worker's evaluator ({}) differs from the one study '{}' was created with ({})",
          identity, entry.record.name, entry.record.evaluator_identity);
    }
    entry.resolved->evaluator->SetCancelFlag(&g_cancel);
  } catch (const Error& e) {
    entry.error =
        fmt::format("cannot build the evaluator of study '{}': {}", entry.record.name, e.what());
  }
  return cache.emplace(study_id, std::move(entry)).first->second;
}

std::optional<std::int64_t> StudyFilter(store::Connection& db, const WorkerOptions& options) {
  if (!options.study) return std::nullopt;
  return store::LoadStudy(db, *options.study).id;
}

// True while an EGO driver holds the study's lock with a valid lease (it enqueues more).
bool DriverAlive(store::Connection& db, std::optional<std::int64_t> study_id) {
  if (!study_id) return false;
  const std::optional<store::EgoDriverHolder> holder = store::LoadEgoDriver(db, *study_id);
  return holder && holder->lease_valid;
}

// Prints "worker: done/total …" on stderr every two seconds until destroyed.
class ProgressReporter {
 public:
  ProgressReporter(const WorkerOptions& options, std::optional<std::int64_t> study_id)
      : options_(options), study_id_(study_id), start_(std::chrono::steady_clock::now()) {
    if (!options.quiet) task_.emplace(std::chrono::seconds(2), [this] { Report(); });
  }

 private:
  void Report() {
    try {
      if (!db_) db_.emplace(OpenExisting(options_.db_path));  // on the reporting thread
      // Finished evaluations of the scope, for progress lines.
      const store::EvaluationCounts c = store::CountEvaluations(*db_, study_id_);
      const long long finished = c.total - c.open;
      if (first_finished_ < 0) first_finished_ = finished;
      const double rate = static_cast<double>(finished - first_finished_) / Seconds(start_);
      const std::string eta = rate > 0 ? fmt::format(", ETA {:.0f} s", c.open / rate) : "";
      std::fprintf(stderr, "worker: %lld/%lld finished (%lld failed), %lld open, %.1f/s%s\n",
                   finished, c.total, c.failed, c.open, rate, eta.c_str());
    } catch (const std::exception&) {
      // Progress is best effort; the claimers report real errors.
    }
  }

  const WorkerOptions& options_;
  std::optional<std::int64_t> study_id_;
  std::chrono::steady_clock::time_point start_;
  std::optional<store::Connection> db_;
  long long first_finished_ = -1;
  std::optional<PeriodicTask> task_;  // last: stopped before what it uses goes
};

// The claim loop proper, a batch of claims at a time (app/claim_batch_size.h). `held` is the
// batch's claims not yet written back, released or failed in a committed step, so that the caller
// can give them back when the loop ends in an exception.
void ClaimLoop(const WorkerOptions& options, int index, store::Connection& db,
               std::vector<store::Claim>& held, WorkerCounts& counts) {
  store::ClaimRequest request;
  request.study_id = StudyFilter(db, options);
  request.worker = fmt::format("w{}-{}", index, getpid());
  request.host = HostName();
  request.lease_s = options.lease_s;
  Heartbeat heartbeat(options.db_path, options.lease_s, &g_cancel);
  std::map<std::int64_t, StudyEntry> studies;
  double backoff_s = 0.002;
  long long claimed = 0;
  int batch_size = 1;

  // How many evaluations the loop claims next: none once it stops or max_claims is reached.
  const auto next_count = [&]() -> int {
    if (g_stop_level.load() != 0) return 0;
    if (options.max_claims <= 0) return batch_size;
    return static_cast<int>(
        std::clamp<long long>(options.max_claims - claimed, 0, static_cast<long long>(batch_size)));
  };
  // The last step's claim attempt and its answer: the first claim of a batch is run even if a stop
  // signal came since, as a claim that ClaimBatch took while the signal arrived is.
  bool next_tried = false;
  std::vector<store::Claim> batch;
  while (next_tried || g_stop_level.load() == 0) {
    if (!next_tried) {
      const int count = next_count();
      if (count <= 0) break;
      batch = store::ClaimBatch(db, request, count);
    }
    next_tried = false;
    if (batch.empty()) {
      if (options.until_idle && !store::AnyOpenEvaluation(db, request.study_id) &&
          !(options.follow_driver && DriverAlive(db, request.study_id))) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(backoff_s));
      backoff_s = std::min(backoff_s * 2.0, options.poll_s);
      continue;
    }
    held = batch;
    backoff_s = 0.002;
    claimed += static_cast<long long>(batch.size());
    std::vector<store::FinishedClaim> finished;
    double evaluated_s = 0.0;
    int evaluated = 0;
    bool stop_now = false;  // a second stop signal: the loop ends after this step
    for (std::size_t i = 0; i < batch.size(); ++i) {
      store::FinishedClaim f;
      f.claim = batch[i];
      const store::Claim& claim = f.claim;
      // A stop signal: the claims not yet started go back to the queue, uncounted.
      if (stop_now || (i > 0 && g_stop_level.load() > 0)) {
        f.kind = store::FinishedClaim::Kind::kRelease;
        f.reason = "worker stopping: not started";
        finished.push_back(std::move(f));
        ++counts.released;
        continue;
      }
      if (claim.cached_result_id) {
        f.kind = store::FinishedClaim::Kind::kCached;
        finished.push_back(std::move(f));
        ++counts.cached;
        continue;
      }
      StudyEntry& study = EvaluatorFor(studies, db, claim.study_id);
      if (!study.error.empty()) {
        f.kind = store::FinishedClaim::Kind::kError;
        f.reason = study.error;
        finished.push_back(std::move(f));
        ++counts.errors;
        continue;
      }
      Condition condition;
      for (const auto& c : study.record.conditions) {
        if (c.id == claim.condition_id) condition = c.condition;
      }
      Fidelity fidelity;
      fidelity.level = study.record.fidelity;

      g_cancel.store(g_stop_level.load() >= 2);  // a cancellation of the previous one is over
      heartbeat.Start(claim);
      const auto start = std::chrono::steady_clock::now();
      EvaluationResult result;
      try {
        result = study.resolved->evaluator->Evaluate(claim.x, condition, fidelity);
      } catch (const std::exception& e) {
        heartbeat.Stop();
        f.kind = store::FinishedClaim::Kind::kError;
        f.reason = fmt::format("evaluator error: {}", e.what());
        finished.push_back(std::move(f));
        ++counts.errors;
        continue;
      }
      result.wall_time_s = Seconds(start);
      heartbeat.Stop();
      evaluated_s += result.wall_time_s;
      ++evaluated;
      if (g_stop_level.load() >= 2) {
        f.kind = store::FinishedClaim::Kind::kRelease;
        f.reason = "worker stopped by a second signal";
        finished.push_back(std::move(f));
        ++counts.released;
        stop_now = true;
        continue;
      }
      f.kind = store::FinishedClaim::Kind::kResult;
      f.provenance.evaluator_identity = study.record.evaluator_identity;
      f.provenance.fidelity = study.record.fidelity;
      f.provenance.wall_time_s = result.wall_time_s;
      f.result = std::move(result);
      finished.push_back(std::move(f));
    }
    batch_size = NextClaimBatchSize(batch_size, evaluated > 0 ? evaluated_s / evaluated : -1.0,
                                    options.lease_s);
    // The batch's write-backs and the next claims: one transaction, one commit.
    const int count = stop_now ? 0 : next_count();
    store::BatchStep step = store::WriteBackBatchAndClaim(db, finished, request, count, held);
    for (std::size_t i = 0; i < finished.size(); ++i) {
      if (finished[i].kind == store::FinishedClaim::Kind::kResult &&
          step.statuses[i] == store::WriteBackStatus::kApplied) {
        ++(finished[i].result.ok() ? counts.done : counts.failed);
      }
    }
    if (stop_now) break;
    next_tried = count > 0;
    batch = std::move(step.next);
  }
}

}  // namespace

void CheckWorkerOptions(const WorkerOptions& options, int min_jobs) {
  const auto refuse = [](const char* field, const std::string& value, const std::string& rule) {
    throw UsageError(OptionMessage(fmt::format("WorkerOptions.{}", field), value, rule));
  };
  if (options.jobs < min_jobs || options.jobs > kMaxJobs) {
    refuse(
        "jobs", std::to_string(options.jobs),
        "not in " + IntervalText(std::to_string(min_jobs), std::to_string(kMaxJobs), false, false));
  }
  if (!(options.lease_s >= kMinLeaseSeconds && options.lease_s <= kMaxLeaseSeconds)) {
    refuse("lease_s", fmt::format("{}", options.lease_s),
           "not in " + IntervalText(fmt::format("{}", kMinLeaseSeconds),
                                    fmt::format("{}", kMaxLeaseSeconds), false, false, "seconds"));
  }
  if (!(options.poll_s >= kMinPollSeconds && options.poll_s <= kMaxPollSeconds)) {
    refuse("poll_s", fmt::format("{}", options.poll_s),
           "not in " + IntervalText(fmt::format("{}", kMinPollSeconds),
                                    fmt::format("{}", kMaxPollSeconds), false, false, "seconds"));
  }
  if (options.max_claims < 0) {
    refuse("max_claims", std::to_string(options.max_claims), "must be >= 0");
  }
  if (options.follow_driver && (!options.until_idle || !options.study)) {
    refuse("follow_driver", "true", "needs until_idle and a study (worker NAME --until-idle)");
  }
}

WorkerCounts RunClaimer(const WorkerOptions& options, int index) {
  CheckWorkerOptions(options, 0);
  WorkerCounts counts;
  store::Connection db = OpenStore(options.db_path, StoreAccess::kWrite);
  std::vector<store::Claim> held;
  try {
    ClaimLoop(options, index, db, held, counts);
  } catch (const store::StorageFullError& e) {
    // A full disk or the file size limit: the failed transaction was rolled back, so the
    // evaluations are as they were before that statement. Give held claims back (small writes
    // that may still fit); if that fails too, their leases expire and any worker or command
    // requeues them.
    std::string fate = "no evaluation was left claimed";
    std::vector<std::string> fates;
    for (const store::Claim& claim : held) {
      fates.push_back(
          store::ReleaseAfterStorageFull(db, claim,
                                         "worker stopped: the database could not be written")
              ? fmt::format("evaluation {} went back to the queue", claim.evaluation_id)
              : fmt::format("evaluation {} goes back to the queue when its lease expires",
                            claim.evaluation_id));
    }
    if (!fates.empty()) fate = fmt::format("{}", fmt::join(fates, "; "));
    throw store::StorageFullError(fmt::format("{}; {}", e.what(), fate), e.kind(),
                                  e.backend_code());
  }
  return counts;
}

WorkerSummary RunWorker(const WorkerOptions& options) {
  CheckWorkerOptions(options, 1);
  std::optional<std::int64_t> study_id;
  {
    // Validate the scope (and the schema) before starting anything.
    store::Connection db = OpenStore(options.db_path, StoreAccess::kWrite);
    study_id = StudyFilter(db, options);
  }
  InstallSignalHandlers();
  const auto start = std::chrono::steady_clock::now();
  WorkerCounts total;
  int exit_code = 0;
  if (options.jobs == 1) {
    ProgressReporter progress(options, study_id);
    total = RunClaimer(options, 0);
  } else {
    std::vector<int> pipes;
    for (int i = 0; i < options.jobs; ++i) {
      int fds[2];
      if (pipe(fds) != 0) throw Error("pipe failed");
      const pid_t pid = fork();
      if (pid < 0) throw Error("fork failed");
      if (pid == 0) {
        close(fds[0]);
        g_children.clear();
        prctl(PR_SET_PDEATHSIG, SIGTERM);  // an orphaned claimer finishes its evaluation and stops
        setpgid(0, 0);  // signals reach claimers through the parent only (once each)
        int code = 0;
        WorkerCounts counts;
        try {
          counts = RunClaimer(options, i);
        } catch (const std::exception& e) {
          std::fprintf(stderr, "rotorstudy: error: worker w%d: %s\n", i, e.what());
          code = 1;
        }
        const std::string line = fmt::format("{} {} {} {} {}\n", counts.done, counts.failed,
                                             counts.cached, counts.released, counts.errors);
        (void)!write(fds[1], line.data(), line.size());
        close(fds[1]);
        _exit(code);
      }
      close(fds[1]);
      g_children.push_back(pid);
      pipes.push_back(fds[0]);
    }
    {
      ProgressReporter progress(options, study_id);
      for (std::size_t i = 0; i < g_children.size(); ++i) {
        int status = 0;
        while (waitpid(g_children[i], &status, 0) < 0 && errno == EINTR) {
        }
        if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) exit_code = 1;
        if (WIFSIGNALED(status)) {
          std::fprintf(stderr, "rotorstudy: worker w%zu was killed by signal %d\n", i,
                       WTERMSIG(status));
        }
        char buffer[256] = {};
        const ssize_t n = read(pipes[i], buffer, sizeof(buffer) - 1);
        close(pipes[i]);
        WorkerCounts c;
        if (n > 0 && std::sscanf(buffer, "%lld %lld %lld %lld %lld", &c.done, &c.failed, &c.cached,
                                 &c.released, &c.errors) == 5) {
          total.done += c.done;
          total.failed += c.failed;
          total.cached += c.cached;
          total.released += c.released;
          total.errors += c.errors;
        }
      }
    }
    g_children.clear();
  }
  WorkerSummary summary;
  summary.counts = total;
  summary.elapsed_s = Seconds(start);
  summary.exit_code = exit_code;
  summary.stop_signal = g_stop_signal.load();
  return summary;
}

std::vector<int> StartBackgroundClaimers(const WorkerOptions& options) {
  CheckWorkerOptions(options, 0);
  std::vector<int> pids;
  for (int i = 0; i < options.jobs; ++i) {
    const pid_t pid = fork();
    if (pid < 0) throw Error("fork failed");
    if (pid == 0) {
      g_children.clear();
      prctl(PR_SET_PDEATHSIG, SIGTERM);
      setpgid(0, 0);
      InstallSignalHandlers();
      int code = 0;
      try {
        RunClaimer(options, i);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "rotorstudy: error: worker w%d: %s\n", i, e.what());
        code = 1;
      }
      _exit(code);
    }
    pids.push_back(pid);
  }
  return pids;
}

void StopBackgroundClaimers(std::vector<int>& pids) {
  for (int pid : pids) kill(pid, SIGTERM);
  for (int pid : pids) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pids.clear();
}

}  // namespace rotorstudy::app
