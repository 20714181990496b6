#pragma once
// Comm over an MPI communicator (MPI build only: SONODEM_MPI).
#include <mpi.h>

#include "parallel/comm.hpp"

namespace sonodem {

class MpiComm final : public Comm {
 public:
  explicit MpiComm(MPI_Comm comm, bool owned = false) : comm_(comm), owned_(owned) {}
  MpiComm(const MpiComm&) = delete;
  MpiComm& operator=(const MpiComm&) = delete;
  int rank() const override;
  int size() const override;
  std::vector<char> allgather(const std::vector<char>& mine, std::vector<std::size_t>& counts) override;
  std::vector<char> gather(const std::vector<char>& mine, std::vector<std::size_t>& counts) override;
  void share_regions(const std::vector<std::vector<Region>>& by_rank) override;
  std::uint64_t sum(std::uint64_t v) override;
  int max(int v) override;
  double min(double v) override;
  void max(int* v, int n) override;
  void broadcast(std::string& text) override;
  std::string write_file(const std::string& path, std::uint64_t size, const std::vector<FilePiece>& pieces) override;
  void barrier() override;
  std::unique_ptr<Comm> split(int color) override;  // owns the new communicator
  ~MpiComm() override;
  MPI_Comm handle() const { return comm_; }

 private:
  MPI_Comm comm_;
  bool owned_;
};

}  // namespace sonodem
