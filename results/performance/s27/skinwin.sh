#!/bin/bash
# usage: skinwin.sh BIN THREADS STOP SKIN_FRACTION SRC -> wall seconds and rebuilds
bin=$1; th=$2; stop=$3; sf=$4; src=$5
d=/tmp/s27/sw_$$; rm -rf $d; cp -r $src $d
sed -i "s/^skin_fraction = .*/skin_fraction = $sf/" $d/case.resolved.toml
if [ "$th" = 1 ]; then cpus=1; else cpus=0,1; fi
s=$(date +%s.%N)
OMP_WAIT_POLICY=active taskset -c $cpus $bin resume $d --threads $th --restart-snapshots --no-plot --stop-at-s $stop -q 2> $d.err
e=$(date +%s.%N)
echo "skin=$sf threads=$th wall=$(echo "$e - $s" | bc) $(tail -c 120 $d.err | tr '\n' ' ' | cut -c1-60)"
rm -rf $d $d.err
