#pragma once
/// A search's batches spread over the processes of an MPI job (`mpirun -np R gaitproof
/// envelope|falsify ...`). Rank 0 runs the search: it decides every batch, keeps the results
/// database and writes every output. For each batch it sends rank r the requests at positions
/// p with p mod R == r, runs its own share on its pool, and gathers the others' results back
/// into request order; the other ranks only run the episodes they are sent. An episode is a
/// pure function of its request, so the database and outputs are those of one process.
///
/// Messages are JSON text: the resolved campaign (once, and again if it changes), each batch's
/// requests (index, scenario, origin), the results (every field of an EpisodeResult, doubles
/// written so that they read back bit for bit), and a last one with rank 0's exit code. The
/// ranks wait for messages by polling with short sleeps, so an idle rank does not spin a core.
#include <memory>
#include <string>
#include <vector>

#include "engine/session.h"

namespace gaitproof::cli {

/// Rank 0's side. Create after MPI_Init; `Finish` before MPI_Finalize.
class MpiBatches {
 public:
  MpiBatches();
  ~MpiBatches();
  /// A ScenarioSessionOptions::executor (engine/session.h).
  std::vector<EpisodeResult> Run(const Campaign& campaign, const std::vector<EpisodeRequest>& requests,
                                 const BatchRunner& local);
  /// Tells every other rank to stop, with the exit code the job ends with.
  void Finish(int exit_code);
  int ranks() const { return size_; }

 private:
  int size_{1};
  std::string campaign_hash_;
  bool finished_{false};
};

/// A rank other than 0: runs the requests it is sent on a pool of `threads` workers until rank
/// 0 finishes; returns rank 0's exit code.
int MpiBatchWorker(int threads);

}  // namespace gaitproof::cli
