# Campaigns across MPI ranks and machines (Debian's OpenMPI, libopenmpi-dev): rank 0 owns the
# store and hands out runs; every rank executes them on its threads (docs/campaigns.md §6).
# The test is its own MPI program, started by mpirun. Under the sanitizers it is left out: the
# MPI runtime keeps process-lifetime allocations that are not ours, and the workflow code it
# drives (dispatcher, workers, the record's wire format) runs under ASan in libs/workflow's tests.
find_package(MPI REQUIRED COMPONENTS C)
emaphm_add_library(NAME cluster DEPS emaphm::workflow emaphm::core PRIVATE_DEPS MPI::MPI_C
                   NO_SANITIZER_TESTS)
# The C API only: mpi.h would otherwise pull in the removed C++ bindings (libmpi_cxx).
target_compile_definitions(emaphm_cluster PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
if(TARGET cluster_mpi_campaign_test)
  target_compile_definitions(cluster_mpi_campaign_test PRIVATE EMAPHM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()
