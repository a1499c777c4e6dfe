// The mpirun tests' entry: doctest on every rank, one report (rank 0's), and
// a failure on any rank fails the run on all of them.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <mpi.h>

#include <cstdio>

int main(int argc, char **argv) {
    MPI_Init(&argc, &argv);
    int rank = 0;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    doctest::Context context(argc, argv);
    if (rank != 0)
        context.setOption("out", "/dev/null");
    const int failed = context.run() != 0 ? 1 : 0;
    int any = 0;
    MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (rank == 0 && any)
        std::printf("mpi tests: a check failed on some rank\n");
    MPI_Finalize();
    return any;
}
