#!/usr/bin/env bash
# Steps on 1, 2 and 4 ranks of the paper specimen and of a 10^5-sphere
# lattice, alternated in one mpirun job (bench/mpi_scaling.cpp): writes
# bench/results/mpi_scaling.json (about 3 minutes on 2 cores). Then
# `tools/docs_tables.py` puts the numbers into README.md and docs/performance.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/build
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
mpirun -np 4 --oversubscribe build/bench/mpi_scaling bench/results/mpi_scaling.json
/usr/bin/python3 tools/docs_tables.py
