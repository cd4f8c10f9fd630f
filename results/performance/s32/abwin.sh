#!/bin/bash
# abwin.sh ROUNDS STOP THREADS: the King composite checkpoint at t = 9.45 s resumed to STOP by the session-start
# binary (A, f6a0a3c) and the new one (B), alternated A B B A; wall seconds of each resume.
A=/tmp/s32/old/build/sheetflow; B=/work/main/build/sheetflow
cd /tmp/s32
for r in $(seq 1 $1); do
  for m in $( [ $((r % 2)) = 1 ] && echo "A B" || echo "B A"); do
    bin=$A; [ $m = B ] && bin=$B
    rm -rf w && cp -r /tmp/s25/king016 w
    s=$(date +%s.%N); OMP_NUM_THREADS=$3 $bin resume w --restart-snapshots --no-plot --stop-at-s $2 --threads $3 > /dev/null 2>&1; e=$(date +%s.%N)
    echo "round $r $m $(echo "$e - $s" | bc)"
  done
done
