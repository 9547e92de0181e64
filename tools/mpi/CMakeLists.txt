# poise_mpi: MPI for a tool's main() when it was started by mpirun (poise-ga, poise-campaign).
# Only the offline tools use it: not in the robot's own build (POISE_WITH_SIM OFF).
if(NOT POISE_WITH_SIM)
  return()
endif()
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(poise_mpi STATIC mpi_session.cpp)
target_link_libraries(poise_mpi PRIVATE MPI::MPI_CXX poise::warnings)
