#!/usr/bin/env bash
# Fuzzes one target: replays its seeds (corpus/NAME) and regressions (regressions/NAME), then
# mutates for SECONDS. New inputs go to WORK/NAME/corpus (kept between runs), a crash, hang or
# memory blow-up to WORK/NAME/crash-*, timeout-*, oom-* or leak-*, and the exit status is not 0.
# Usage: run.sh BIN_DIR NAME SECONDS WORK [libFuzzer flags...]
set -euo pipefail
bin=$1 name=$2 seconds=$3 work=$4/$2
shift 4
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work/corpus"
flags=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=512
       -print_final_stats=1 -artifact_prefix="$work/")
[ -f "$here/dict/$name.dict" ] && flags+=(-dict="$here/dict/$name.dict")
dirs=("$work/corpus" "$here/corpus/$name")
[ -d "$here/regressions/$name" ] && dirs+=("$here/regressions/$name")
export LSAN_OPTIONS="suppressions=$here/../lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
exec "$bin/fuzz_$name" "${flags[@]}" "$@" "${dirs[@]}"
