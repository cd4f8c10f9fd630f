#!/bin/bash
# usage: window.sh BIN THREADS STOP [tag]  -> prints wall seconds
bin=$1; th=$2; stop=$3; tag=${4:-x}
d=/tmp/s25/win_$tag_$$; rm -rf $d; cp -r ${SRC:-/tmp/s25/king016} $d
if [ "$th" = 1 ]; then cpus=1; else cpus=0,1; fi
s=$(date +%s.%N)
OMP_WAIT_POLICY=active taskset -c $cpus $bin resume $d --threads $th --restart-snapshots --no-plot --stop-at-s $stop -q 2> $d.err
e=$(date +%s.%N)
echo "$tag threads=$th wall=$(echo "$e - $s" | bc)"
[ -n "$KEEP" ] && echo $d || rm -rf $d
