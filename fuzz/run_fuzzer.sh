#!/usr/bin/env bash
# Runs one libFuzzer harness for SECONDS on a fresh temporary corpus seeded with SEED files, as the
# unprivileged user when run as root (the harnesses write only into their own temporary folders),
# niced, and prints libFuzzer's summary. Exit status: libFuzzer's (0 = no crash).
#   fuzz/run_fuzzer.sh FUZZER SECONDS [SEED...]
# A crash leaves its input in the corpus folder's parent, named crash-*; the folder is kept then.
set -euo pipefail
fuzzer=$(realpath "$1") seconds=$2
shift 2
work=$(mktemp -d "${TMPDIR:-/tmp}/contacto_fuzz_XXXXXX")
mkdir "$work/corpus"
# Seeds longer than the inputs' maximum length (64 KiB) are cut after their last whole line within it.
# Each seed gets its own name (the shipped robots' files share names: contacts.yaml).
i=0
for seed in "$@"; do
  i=$((i + 1))
  name="seed$i-$(basename "$seed")"
  if [ "$(stat -c %s "$seed")" -le 65536 ]; then
    cp -- "$seed" "$work/corpus/$name"
  else
    head -c 65536 "$seed" | sed '$d' > "$work/corpus/$name"
  fi
done
as_user=()
if [ "$(id -u)" -eq 0 ]; then
  chown -R 65534:65534 "$work"
  if setpriv --reuid=65534 --regid=65534 --clear-groups test -x "$fuzzer"; then
    as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups)
  else  # a checkout in a private folder: the harness writes only into $work anyway
    echo "run_fuzzer: uid 65534 cannot run $fuzzer; running it as root" >&2
  fi
fi
set +e
supp=$(cd "$(dirname "$0")" && pwd)/lsan.supp
(cd "$work" && TMPDIR="$work" LSAN_OPTIONS="suppressions=$supp" nice -n 10 "${as_user[@]}" "$fuzzer" -max_total_time="$seconds" -rss_limit_mb=4096 \
   -timeout=60 -max_len=65536 -print_final_stats=1 "$work/corpus" > "$work/log.txt" 2>&1)
rc=$?
set -e
grep -E "^(Done|stat::number_of_executed_units|==[0-9]+==ERROR|SUMMARY)|Test unit written" "$work/log.txt" || true
if [ $rc -eq 0 ]; then
  rm -rf -- "$work"  # the temporary folder made above
else
  tail -n 40 "$work/log.txt"
  echo "run_fuzzer: $fuzzer failed (exit $rc); inputs and log kept in $work" >&2
fi
exit $rc
