# poise_mpi: MPI for a tool's main() when it was started by mpirun (poise-ga, poise-campaign).
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(poise_mpi STATIC mpi_session.cpp)
target_link_libraries(poise_mpi PRIVATE MPI::MPI_CXX poise::warnings)
