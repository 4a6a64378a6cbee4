#!/bin/bash
# The coupled run under MPI (doc/model.md section 10): the fibres spread over 1, 2 and 3 processes, each
# with 1 and 2 threads, give the one-process force.csv, cell_states.csv, motor_unit_states.csv, firings.csv and fibre
# output bit for bit; process 0 alone writes and talks; the fibre output thinned; a checkpoint resumes on its own
# process count only; more processes than cables and a write failing on one process stop every process with one
# message.
# Usage: mpi_run_test.sh MUSCULUS SCENARIO WORK_DIR
set -u
musculus=$1 scenario=$2 work=$3
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
failures=0
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }
# 40 ms of the quick scenario, one figure-free run per case.
common=(--no-plot -p "Recruitment/End time=40" -p "Output/ParaView interval=10")

# The one-process reference; its caches (rest state, A_2^max) seed every other run's folder, so
# that each computes only the run itself.
"$musculus" run "$scenario" -o ref -q "${common[@]}" -p "General/Threads=1" || fail "reference run"
seed() { mkdir -p "$1" && cp ref/rest_state.json ref/a2_max.json "$1"/; }
same() { # same DIR WHAT: DIR's outputs equal the reference's, bit for bit
  for f in force.csv cell_states.csv motor_unit_states.csv firings.csv fibres_0002.vtp; do
    cmp -s "ref/$f" "$1/$f" || fail "$2: $f differs from the one-process run"
  done
}

for n in 1 2 3; do
  for threads in 1 2; do
    dir=np$n-t$threads
    seed $dir
    timeout 300 mpirun -np $n "$musculus" run "$scenario" -o $dir "${common[@]}" \
      -p "General/Threads=$threads" > $dir.out 2> $dir.err || fail "$dir: exit status $?"
    same $dir "$n processes, $threads threads"
    [ "$(grep -c 'outputs in' $dir.out)" = 1 ] || fail "$dir: the closing lines printed other than once"
    [ "$(grep -c 'done in' $dir.err)" = 1 ] || fail "$dir: the progress line printed other than once"
  done
done

# Stopped on 2 processes, refused on 3, resumed on 2: the whole run's outputs.
seed stop
timeout 300 mpirun -np 2 "$musculus" run "$scenario" -o stop -q "${common[@]}" \
  -p "General/Threads=1" --stop-at 15 || fail "stopping run: exit status $?"
[ -f stop/checkpoint-process-1.bin ] || fail "no checkpoint of process 1"
timeout 300 mpirun -np 3 "$musculus" run --resume stop -q --no-plot 2> other.err
status=$?
[ $status = 1 ] || fail "resume on 3 processes of a 2-process checkpoint: exit status $status, expected 1"
[ "$(grep -c 'written by 2 process(es), this run has 3' other.err)" = 1 ] ||
  fail "resume on 3 processes: expected one message naming both counts, got: $(cat other.err)"
timeout 300 mpirun -np 2 "$musculus" run --resume stop -q --no-plot || fail "resume: exit status $?"
same stop "stopped and resumed on 2 processes"

# Fibre output thinned (Output/Fibre every = 4): 13 of the 52 fibres, on 2 processes.
seed thin
timeout 300 mpirun -np 2 "$musculus" run "$scenario" -o thin -q "${common[@]}" \
  -p "Output/Fibre every=4" || fail "thinned fibre output: exit status $?"
lines=$(grep -a -o 'NumberOfLines="[0-9]*"' thin/fibres_0002.vtp)
[ "$lines" = 'NumberOfLines="13"' ] || fail "Fibre every = 4: expected 13 of 52 fibres, got $lines"

# More processes than cables: one message, exit status 1.
timeout 300 mpirun -np 3 "$musculus" run "$scenario" -o few -q "${common[@]}" \
  -p "Motor units/Number of motor units=2" 2> few.err
status=$?
[ $status = 1 ] || fail "3 processes for 2 cables: exit status $status, expected 1"
[ "$(grep -c '3 processes for 2 cables' few.err)" = 1 ] ||
  fail "3 processes for 2 cables: expected one message, got: $(cat few.err)"

# A checkpoint that process 1 alone cannot write (a folder in its file's place): every process
# stops (no hang), process 0 reports process 1's error, exit status 1.
seed blocked && mkdir -p blocked/checkpoint-process-1.bin
timeout 300 mpirun -np 2 "$musculus" run "$scenario" -o blocked -q "${common[@]}" 2> blocked.err
status=$?
[ $status = 1 ] || fail "a checkpoint process 1 cannot write: exit status $status, expected 1 (124: hang)"
[ "$(grep -c 'checkpoint-process-1.bin.*(process 1)' blocked.err)" = 1 ] ||
  fail "a checkpoint process 1 cannot write: expected one message naming it, got: $(cat blocked.err)"

[ $failures = 0 ] && echo "all MPI run checks passed"
exit $((failures > 0))
