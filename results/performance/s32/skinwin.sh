#!/bin/bash
# skinwin.sh ROUNDS STOP "FRACTIONS": the King composite checkpoint at t = 9.45 s resumed to STOP on two threads with
# time.skin_fraction set in the copy's case.resolved.toml, the fractions in rotated order each round; wall seconds.
B=/work/main/build/sheetflow
cd /tmp/s32
read -ra F <<< "$3"
n=${#F[@]}
for r in $(seq 1 $1); do
  for m0 in $(seq 0 $((n - 1))); do
    f=${F[$(( (m0 + r) % n ))]}
    rm -rf sw && cp -r /tmp/s25/king016 sw && sed -i "s/^skin_fraction = .*/skin_fraction = $f/" sw/case.resolved.toml
    s=$(date +%s.%N); $B resume sw --restart-snapshots --no-plot --stop-at-s $2 > /dev/null 2>&1; e=$(date +%s.%N)
    echo "round $r skin $f $(echo "$e - $s" | bc)"
  done
done
