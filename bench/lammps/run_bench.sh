#!/bin/bash
# Run the LAMMPS PMB tube throughput benchmark (N = 35k/140k/280k, 1 and 2 MPI
# ranks, 3 repeats each, one job at a time), plus the options below.  Needs Debian's `lammps` and `time`.
# Usage: bash run_bench.sh [workdir]   (default /tmp/lmp_tube; data files are big)
# WAIT_IDLE=S: before each run wait up to S seconds for both cores to be >=90% idle.
# Env NS="35000 ..." / NPS="1 2" / REPS="1 2 3" restrict the sweep.
set -e
idle_pct() { read -r _ a b c d e f g _ < /proc/stat; t1=$((a+b+c+d+e+f+g)); i1=$d; sleep 2
             read -r _ a b c d e f g _ < /proc/stat; echo $(( 100*(d-i1)/(a+b+c+d+e+f+g-t1) )); }
wait_idle() { local t0=$SECONDS; IDLE=$(idle_pct)
              while [ "$IDLE" -lt 90 ] && [ $((SECONDS-t0)) -lt ${WAIT_IDLE:-0} ]; do IDLE=$(idle_pct); done; }
here=$(cd "$(dirname "$0")" && pwd); wd=${1:-/tmp/lmp_tube}
mkdir -p "$wd" && cd "$wd" && cp "$here/in.tube_pmb" .
export OMP_NUM_THREADS=1
declare -A steps=([35000]=600 [140000]=300 [280000]=300)
for N in ${NS:-35000 140000 280000}; do
  [ -f tube_$N.data ] || /usr/bin/python3 "$here/gen_tube.py" $N
  for np in ${NPS:-1 2}; do for rep in ${REPS:-1 2 3}; do
    tag=N${N}_np${np}_r${rep}${TAG}; wait_idle
    mpirun --allow-run-as-root --oversubscribe -np $np sh -c \
      "/usr/bin/time -v -o mem.$tag.\$OMPI_COMM_WORLD_RANK lmp -in in.tube_pmb -var case tube_$N -var nsteps ${steps[$N]} -log log.$tag -screen none"
    lt=$(awk '/^Loop time/{print $4; exit}' log.$tag)
    na=$(awk '/^Loop time/{print $(NF-1); exit}' log.$tag)
    rss=$(awk '/Maximum resident/{s+=$NF} END{print s}' mem.$tag.*)
    ps=$(awk -v n=$na -v s=${steps[$N]} -v t=$lt 'BEGIN{printf "%.4g", n*s/t}')
    # N ranks rep atoms steps loop_time[s] sum_maxRSS[kB] particle-steps/s load1 idle%_before
    echo "$N $np $rep $na ${steps[$N]} $lt $rss $ps $(cut -d' ' -f1 /proc/loadavg) $IDLE" | tee -a results.txt
  done; done
done
