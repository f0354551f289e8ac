// Migration steps that SQL alone cannot do, run inside the migration's transaction right after
// its SQL (store/schema.cc). Each is keyed by the migration version it belongs to.
#pragma once

#include "store/sqlite.h"

namespace rotorstudy::store {

// Runs the code of migration `version`, if it has any.
void RunMigrationCode(Connection& connection, int version);

// Migration 0006: command studies' evaluator identities gain the variable names and order, the
// declared outputs and the environment (command:v1 -> v2). Each such study's design points are
// re-keyed under its new identity; an evaluation whose cached result came from a study that is
// no longer the same problem is queued again, so every result stays with the problem that
// produced it. Other studies, and studies whose stored spec no longer resolves, are untouched.
// Returns the number of evaluations queued again.
int RekeyCommandIdentities(Connection& connection);

}  // namespace rotorstudy::store
