#!/bin/bash
B=/tmp/capdem_mu
/usr/bin/time -v $B wet /work/main/paper/agglomerates/dry4000.ck --liquid-content 0.0001 --viscosity 0.001 --max-time 1e-3 --output wet4000_0.01_mu1e-3.ck > wet.log 2>&1
/usr/bin/time -v $B impact wet4000_0.01_mu1e-3.ck --velocity 5.2 --dump-every 0 --checkpoint-every 0 --output impact_5.2 > impact_5.2.log 2>&1
/usr/bin/time -v $B impact wet4000_0.01_mu1e-3.ck --velocity 3 --dump-every 0 --checkpoint-every 0 --output impact_3 > impact_3.log 2>&1
