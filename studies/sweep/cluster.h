// The MPI ranks a sweep runs on (Open MPI), behind a small interface so that a build without MPI
// still compiles. MPI is initialised only when a launcher started the process (Open MPI's mpirun:
// OMPI_COMM_WORLD_SIZE; Slurm's srun with PMIx or PMI2: PMIX_RANK or PMI_SIZE): a plain run is one
// process, never an MPI singleton.
#pragma once

#include <string>
#include <vector>

namespace concord {

class Cluster {
 public:
  // Throws InputError when started by mpirun with more than one rank and concord was not
  // compiled with MPI.
  Cluster();
  ~Cluster();  // MPI_Finalize when this object initialised MPI
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool distributed() const { return size_ > 1; }
  // Worker threads may call Send (serialised by the caller): MPI_THREAD_SERIALIZED or better.
  bool threads_may_send() const { return threads_may_send_; }

  // Collective: rank 0's value reaches every rank.
  void Broadcast(std::vector<int>& values) const;
  void Send(const std::string& text, int to) const;  // blocking, tag 1
  std::string Receive(int* from) const;             // from any rank, tag 1
  void Barrier() const;

  static bool CompiledWithMpi();

 private:
  int rank_ = 0, size_ = 1;
  bool initialised_ = false, threads_may_send_ = true;
};

}  // namespace concord
