#include "sweep/worker_job.hpp"

#include <iostream>

#include "results_schema/results_reader.hpp"
#include "sweep/job_kind.hpp"

namespace cavopt {

int RunWorkerJob(const WorkerJob& w) {
  try {
    CaseSpec spec;
    WorkerJob job = w;
    {
      const ResultsReader reader(w.db_path, w.busy_timeout_s);
      spec = reader.Job(w.job_id).spec;
      if (w.attempt)
        if (const std::optional<AttemptRecord> a = reader.Attempt(w.job_id, *w.attempt)) {
          job.seed_attempt = a->seed_attempt;
          job.start = a->start;
          job.seed_import = a->seed_import;
        }
    }
    const JobKinds kinds;
    return kinds.For(spec).Execute(job, spec);
  } catch (const SqliteError& e) {
    std::cerr << (e.IsUnavailable() ? "database unavailable: " : "worker error: ") << e.what()
              << std::endl;
    return e.IsUnavailable() ? kWorkerStoreUnavailable : kWorkerError;
  } catch (const std::exception& e) {
    std::cerr << "worker error: " << e.what() << std::endl;
    return kWorkerError;
  }
}

}  // namespace cavopt
