#!/bin/bash
# probe_run.sh STOP [ENV...]: resumed King window 9.45 -> STOP with the probe binary, per-step kcycles per point
cd /tmp/s32 && rm -rf kp && cp -r /tmp/s25/king016 kp && /usr/bin/time -f "%e s" env "${@:2}" /tmp/s32/wt/build/sheetflow resume kp --restart-snapshots --no-plot --stop-at-s $1 2>&1 | grep -E "^P0[1-9]|^P1|^P2| s$" | awk '{if (NF==2) print; else printf "%s %.0f %.0f | ", $1, $2*1000/$4, $3*1000/$5}'
