// `kytoon study STUDY.toml`: a parameter study (app/study_file.h) run case by case, serially,
// on threads or on MPI ranks, into a result folder that grows as cases finish
// (docs/studies.md): journal.csv while it runs, then study.csv (one row per case, in case
// order, whatever ran it), study.json and the plot study.png / study.svg.
#pragma once

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/study_file.h"

namespace kytoon::app {

struct StudyRequest {
  std::string file;                 // the study file
  std::optional<std::string> out;   // default kytoon-results/<study file's stem>
  bool resume = false;              // continue the study in `out`: its finished cases stay
  bool force = false;               // replace an unfinished study or a result of another kind
  int threads = 0;                  // cases at a time in each process; 0: one per core, one
                                    // per rank under MPI
  bool plot = true;                 // write study.png / study.svg
};

inline constexpr int kMaxStudyThreads = 4096;

// A rank other than 0 of an MPI study that ends without a message of its own (rank 0 says
// what happened): main() returns `code`.
struct QuietExit {
  int code = 0;
};

// The columns of study.csv: case, the parameters, status, error, then the results of the
// study's kind (docs/studies.md, "Results").
std::vector<std::string> study_columns(const StudyDefinition& study);

// One case computed: the cells of its study.csv row (the columns above), as text. A case that
// fails (bad value, a model limitation, a numerical failure) gives status "failed" and its
// message; the study goes on.
std::vector<std::string> run_study_case(const StudyDefinition& study, std::size_t index,
                                        const StudyCase& c);

// Runs the request. Under mpirun (app/mpi_transport.h) rank 0 writes the folder and hands
// the cases out one at a time to the ranks that ask (its own threads too); every other rank
// computes and sends each case's row back as it finishes. Throws InputError (exit 2) for a
// bad study file or folder, before any case runs.
void run_study_command(const StudyRequest& request, std::ostream& out, bool show_progress);

}  // namespace kytoon::app
