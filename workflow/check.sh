#!/usr/bin/env bash
# Runs workflow/Snakefile locally on a synthetic class and checks that the merged results are
# the single-process run's, byte for byte (docs/cluster.md; .ci/run calls this).
#
#   workflow/check.sh [GNATHOS] [WORKDIR]
#
# GNATHOS: the gnathos binary (default target/release/gnathos). WORKDIR: scratch folder
# (default target/ci-cohort, emptied first). Snakemake comes from the venv target/snakemake-venv,
# created and filled from PyPI (pinned versions) when missing: rerunning is idempotent.
# Environment: SPECIMENS (8), VERTICES (3000), STUDY_CHUNK (2), VALIDATE_CHUNK (14), CORES (2).
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/.."
GNATHOS=$(realpath "${1:-target/release/gnathos}")
WORK=${2:-target/ci-cohort}
SPECIMENS=${SPECIMENS:-8}
VERTICES=${VERTICES:-3000}
SNAKEMAKE_VERSION=9.27.1
SLURM_PLUGIN_VERSION=2.8.0
VENV=target/snakemake-venv

if ! "$VENV/bin/snakemake" --version 2>/dev/null | grep -qx "$SNAKEMAKE_VERSION"; then
  if ! python3 -m venv "$VENV"; then
    # A Debian python3 without its venv module (snakemake needs Python >= 3.11).
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq && apt-get install -y -qq python3-venv >/dev/null
    python3 -m venv "$VENV"
  fi
  "$VENV/bin/pip" install --quiet --disable-pip-version-check \
    "snakemake==$SNAKEMAKE_VERSION" "snakemake-executor-plugin-slurm==$SLURM_PLUGIN_VERSION"
fi
echo "snakemake $("$VENV/bin/snakemake" --version)"

rm -rf "$WORK"
mkdir -p "$WORK"
WORK=$(realpath "$WORK")
"$GNATHOS" synth --specimens "$SPECIMENS" --vertices "$VERTICES" --out "$WORK/class" --quiet >/dev/null

# The single-process run: the truth the merged shards must equal.
"$GNATHOS" study "$WORK/class/study.toml" --out "$WORK/single/study" --json >/dev/null
"$GNATHOS" validate "$WORK/class/study.toml" --out "$WORK/single/validation" --json >/dev/null

# The workflow runs gnathos through a wrapper that, while FAIL_SHARD=K is set, fails validation
# shard K (a crashed cluster job); the environment does not change the jobs' commands, so the
# rerun resumes rather than starting over.
wrapper="$WORK/gnathos-wrapper"
cat >"$wrapper" <<EOF_WRAPPER
#!/usr/bin/env bash
if [ "\$1" = validate ] && [ -n "\${FAIL_SHARD:-}" ]; then
  prev=
  for a in "\$@"; do
    if [ "\$prev" = --shard ] && [ "\$((10#\${a%%/*}))" = "\$FAIL_SHARD" ]; then
      echo "injected failure of validation shard \$a" >&2
      exit 1
    fi
    prev=\$a
  done
fi
exec "$GNATHOS" "\$@"
EOF_WRAPPER
chmod +x "$wrapper"
run_workflow() {
  "$VENV/bin/snakemake" -s workflow/Snakefile --cores "${CORES:-2}" --quiet all \
    --directory "$WORK" --keep-going \
    --config study=class/study.toml out=cohort "gnathos=$wrapper" \
      "study_chunk=${STUDY_CHUNK:-2}" "validate_chunk=${VALIDATE_CHUNK:-14}"
}
status=0
parts() { find "$WORK/cohort/parts" -name '*.cbor' | xargs stat -c '%i %n' | LC_ALL=C sort; }

# 1. Validation shard 2 fails: every other shard finishes, no merge, no report.
if FAIL_SHARD=2 run_workflow >"$WORK/failed-run.log" 2>&1; then
  echo "FAIL: the workflow succeeded although validation shard 2 failed" >&2
  status=1
fi
if [ -n "$(find "$WORK/cohort/parts" -name '*.part-2-of-*' -path '*validate*')" ] \
  || [ -e "$WORK/cohort/report.html" ]; then
  echo "FAIL: a failed shard left its part, or the report was written without it" >&2
  status=1
fi
before=$(parts)

# 2. The rerun redoes only the failed shard (the others keep their inodes: an atomic rewrite
#    would give new ones), then merges and reports.
run_workflow >"$WORK/resumed-run.log" 2>&1 || { cat "$WORK/resumed-run.log" >&2; exit 1; }
after=$(parts)
new=$(comm -13 <(echo "$before") <(echo "$after"))
if [ "$(comm -23 <(echo "$before") <(echo "$after"))" != "" ] || [ "$(echo "$new" | wc -l)" != 1 ] \
  || ! echo "$new" | grep -q 'validate.part-0*2-of-'; then
  echo "FAIL: the rerun did not redo exactly the failed shard; new parts: $new" >&2
  status=1
fi

# 3. The merged results are the single-process run's, byte for byte.
for dir in study validation; do
  if ! diff -r "$WORK/single/$dir" "$WORK/cohort/$dir" >/dev/null; then
    echo "FAIL: $WORK/cohort/$dir differs from the single-process $WORK/single/$dir:" >&2
    diff -rq "$WORK/single/$dir" "$WORK/cohort/$dir" >&2 || true
    status=1
  fi
done
test -s "$WORK/cohort/report.html" || { echo "FAIL: no $WORK/cohort/report.html" >&2; status=1; }
if [ "$status" = 0 ]; then
  n=$(find "$WORK/cohort/parts" -name '*.cbor' | wc -l)
  echo "cohort workflow: $SPECIMENS specimens x ~$VERTICES vertices, $n part files; a failed shard resumed alone; merged study and validation byte-identical to the single-process run"
fi
exit "$status"
