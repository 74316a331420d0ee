// An MPI datatype of `count` consecutive items, committed while the object
// lives: how the ranks count in blocks, rows or records instead of bytes,
// so that no count or displacement passes MPI's int however large the data.
// Internal to mpi/ (it includes mpi.h).
#pragma once

#include <mpi.h>

namespace isocut {

class ContiguousType {
  public:
    ContiguousType(int count, MPI_Datatype item)
    {
        MPI_Type_contiguous(count, item, &type_);
        MPI_Type_commit(&type_);
    }
    ~ContiguousType() { MPI_Type_free(&type_); }
    ContiguousType(const ContiguousType&) = delete;
    ContiguousType& operator=(const ContiguousType&) = delete;
    MPI_Datatype get() const { return type_; }

  private:
    MPI_Datatype type_;
};

}  // namespace isocut
