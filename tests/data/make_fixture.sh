#!/usr/bin/env bash
# Writes tests/data/schema_v<N>.db with the current binary: a small database holding every kind
# of row (studies of each kind, a sample, done, failed, cached and queued evaluations). Run it once
# whenever a migration is added, BEFORE adding the migration, and commit the file: the schema test
# then upgrades every past version's fixture. Usage: tests/data/make_fixture.sh build/cli/rotorstudy
set -euo pipefail
binary=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
examples=$(cd "$here/../../examples/benchmarks" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
db="$work/fixture.db"
rs() { "$binary" --db "$db" --quiet "$@" >/dev/null; }
rs study create --spec "$examples/branin.toml"
rs sample branin --olh 8
rs worker --until-idle
rs study create --spec "$examples/zdt1.toml"
rs sample zdt1 --olh 4
rs worker --until-idle
cat > "$work/failing.toml" <<'TOML'
[study]
name = "failing"
seed = 1
[problem]
kind = "command"
argv = ["sh", "-c", "echo '{\"failed\": \"did not converge\"}'"]
[[design_variables]]
name = "t"
lower = 0.0
upper = 1.0
units = "m"
[[outputs]]
name = "y"
TOML
rs study create --spec "$work/failing.toml"
rs enqueue failing --point 0.5
rs worker --until-idle
rs enqueue branin --point 1,2
# The same program declared three ways (variables a, b; b, a; an extra output h): before schema 6
# their evaluator identities were equal, so the second and third got the first one's result.
for variant in "order-ab:a:b:f" "order-ba:b:a:f" "extra-h:a:b:f,h"; do
  IFS=: read -r name first second outputs <<<"$variant"
  {
    printf '[study]\nname = "%s"\nseed = 1\n[problem]\nkind = "command"\nworking_directory = "/"\n' "$name"
    printf '%s\n' "argv = [\"python3\", \"-c\", 'import json, sys; v = json.load(sys.stdin)[\"variables\"]; print(json.dumps({\"f\": v[\"a\"]}))']"
    printf '[[design_variables]]\nname = "%s"\nlower = 0.0\nupper = 1.0\n' "$first" "$second"
    for output in ${outputs//,/ }; do printf '[[outputs]]\nname = "%s"\n' "$output"; done
  } >"$work/$name.toml"
  rs study create --spec "$work/$name.toml"
  rs enqueue "$name" --point 0.25,0.75
  rs worker --until-idle
done
version=$(sqlite3 "$db" "PRAGMA user_version")
sqlite3 "$db" "PRAGMA wal_checkpoint(TRUNCATE); VACUUM;"
cp "$db" "$here/schema_v${version}.db"
echo "wrote $here/schema_v${version}.db"
