// Active/passive run repository; see active_run_store.h.
#include "store/active_run_store.h"

#include <fmt/format.h>

#include "store/database.h"
#include "store/sql_util.h"

namespace rotorstudy::store {

std::int64_t RecordActiveRun(Connection& connection, const NewActiveRun& run) {
  std::int64_t run_id = 0;
  WithRetry([&] {
    Transaction tx(connection);
    Statement insert = connection.Prepare(fmt::format(
        "INSERT INTO active_run (study_id, approach, parent_evaluation_id, control, created_at) "
        "VALUES (?, ?, ?, ?, {}) RETURNING active_run_id",
        kNowSql));
    insert.Bind(1, run.study_id).Bind(2, run.approach).Bind(3, run.parent_evaluation_id);
    insert.Bind(4, run.control);
    insert.Step();
    run_id = insert.Int(0);
    insert.Run();
    Statement member = connection.Prepare(
        "INSERT INTO active_run_member (active_run_id, position, design, treatment, w_alpha, "
        "evaluation_id) VALUES (?, ?, ?, ?, ?, ?)");
    for (std::size_t i = 0; i < run.members.size(); ++i) {
      const ActiveRunMember& m = run.members[i];
      member.Reset();
      member.Bind(1, run_id).Bind(2, static_cast<std::int64_t>(i)).Bind(3, m.design);
      member.Bind(4, m.treatment).Bind(5, m.w_alpha).Bind(6, m.evaluation_id);
      member.Run();
    }
    tx.Commit();
  });
  return run_id;
}

}  // namespace rotorstudy::store
