// SPDX-License-Identifier: MIT
// The MPI engine: rank 0 opens the database, deals one case at a time to whichever rank asks
// (a worker's request carries its previous result), and is the only writer.
#include <cstdlib>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "frictionlab/core/error.hpp"
#include "frictionlab/sweep/sweep.hpp"

#ifdef FRICTIONLAB_HAVE_MPI
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#endif

namespace frictionlab::sweep {

#ifdef FRICTIONLAB_HAVE_MPI
namespace {

bool g_initialized = false;
constexpr int kTagResult = 1;  // worker -> rank 0: a (possibly empty) result, i.e. "give me work"
constexpr int kTagWork = 2;    // rank 0 -> worker: a case index, or -1: stop

// Started by mpirun (OpenMPI) or srun/PMIx, as opposed to a plain run of the program.
bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

std::string encode(const CaseRow& r) {
  nlohmann::json m = nlohmann::json::array();
  for (const auto& [name, value] : r.metrics) m.push_back({name, std::isfinite(value) ? nlohmann::json(value) : nlohmann::json()});
  nlohmann::json j{{"i", r.index}, {"s", r.seed},  {"o", r.overrides_json}, {"ok", r.ok}, {"msg", r.message},
                   {"w", r.wall_s}, {"h", r.host}, {"r", r.rank},           {"m", m},     {"t", r.trace_csv}};
  return j.dump();
}

CaseRow decode(const std::string& text) {
  const auto j = nlohmann::json::parse(text);
  CaseRow r;
  r.index = j.at("i").get<std::size_t>();
  r.seed = j.at("s").get<std::uint64_t>();
  r.overrides_json = j.at("o").get<std::string>();
  r.ok = j.at("ok").get<bool>();
  r.message = j.at("msg").get<std::string>();
  r.wall_s = j.at("w").get<double>();
  r.host = j.at("h").get<std::string>();
  r.rank = j.at("r").get<int>();
  for (const auto& e : j.at("m"))
    r.metrics.emplace_back(e.at(0).get<std::string>(), e.at(1).is_null() ? std::nan("") : e.at(1).get<double>());
  r.trace_csv = j.at("t").get<std::string>();
  return r;
}

RunSummary run_rank0(const Spec& spec, const RunOptions& options, int size) {
  int ok = 1;
  std::string error;
  std::unique_ptr<WriterLock> lock;
  std::unique_ptr<Store> store;
  try {
    lock = std::make_unique<WriterLock>(options.db);
    store = std::make_unique<Store>(Store::open_for(options.db, meta_for(spec, options.shard.text()), options.journal));
  } catch (const InvalidParameter& e) {
    ok = 0;
    error = e.what();
  }
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) throw InvalidParameter(error);

  RunSummary sum;
  const std::vector<std::size_t> todo = cases_to_run(spec, options.shard, store->finished(), sum);

  auto stopped = [&] { return options.stop && options.stop->load(); };
  std::size_t next = 0, failed_now = 0;
  int active = size - 1;
  std::vector<CaseRow> batch;
  auto last_commit = std::chrono::steady_clock::now();
  auto commit = [&] {
    for (const auto& r : batch) failed_now += r.ok ? 0 : 1;
    sum.ran += store->insert(batch);
    batch.clear();
    last_commit = std::chrono::steady_clock::now();
  };
  auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  while (active > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    const auto now = std::chrono::steady_clock::now();
    if (!batch.empty() &&
        (batch.size() >= options.batch || std::chrono::duration<double>(now - last_commit).count() >= options.batch_seconds))
      commit();
    if (options.progress && now - last_progress > std::chrono::milliseconds(250)) {
      last_progress = now;
      const double t = std::chrono::duration<double>(now - t0).count();
      const double rate = static_cast<double>(sum.ran + batch.size()) / t;
      std::fprintf(stderr, "\r%zu/%zu cases, %zu failed, %.2f cases/s, %d ranks working   ", sum.skipped + sum.ran + batch.size(),
                   sum.total, failed_now, rate, active);
      std::fflush(stderr);
    }
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int len = 0;
    MPI_Get_count(&st, MPI_CHAR, &len);
    std::string buf(static_cast<std::size_t>(len), '\0');
    MPI_Recv(buf.data(), len, MPI_CHAR, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (len > 0) batch.push_back(decode(buf));
    long long assign = -1;
    if (!stopped() && next < todo.size()) assign = static_cast<long long>(todo[next++]);
    MPI_Send(&assign, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
    if (assign < 0) --active;
  }
  commit();
  if (options.progress) std::fprintf(stderr, "\n");
  const auto counts = store->counts();
  sum.failed = counts.failed;
  sum.remaining = sum.total - std::min(sum.total, counts.ok + counts.failed);
  sum.interrupted = sum.remaining > 0 && stopped();
  return sum;
}

RunSummary run_worker(const Spec& spec, int rank) {
  int ok = 0;
  MPI_Bcast(&ok, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (!ok) throw InvalidParameter("");  // rank 0 says why
  std::string result;  // empty: the first request
  while (true) {
    MPI_Send(result.data(), static_cast<int>(result.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
    long long index = -1;
    MPI_Recv(&index, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (index < 0) break;
    result = encode(run_case(spec, make_case(spec, static_cast<std::size_t>(index)), rank));
  }
  return {};
}

}  // namespace

void mpi_init(int* argc, char*** argv) {
  if (!launched_by_mpi()) return;
  int flag = 0;
  MPI_Initialized(&flag);
  if (!flag) {
    MPI_Init(argc, argv);
    g_initialized = true;
  }
}

void mpi_finalize() {
  if (!g_initialized) return;
  int flag = 0;
  MPI_Finalized(&flag);
  if (!flag) MPI_Finalize();
  g_initialized = false;
}

int mpi_rank() {
  int r = 0;
  if (g_initialized) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int mpi_size() {
  int s = 1;
  if (g_initialized) MPI_Comm_size(MPI_COMM_WORLD, &s);
  return s;
}

bool mpi_available() { return g_initialized && mpi_size() > 1; }

RunSummary run_mpi(const Spec& spec, const RunOptions& options) {
  const int rank = mpi_rank(), size = mpi_size();
  if (size < 2) return run_threads(spec, options);
  return rank == 0 ? run_rank0(spec, options, size) : run_worker(spec, rank);
}

#else  // built without MPI

void mpi_init(int*, char***) {}
void mpi_finalize() {}
int mpi_rank() { return 0; }
int mpi_size() { return 1; }
bool mpi_available() { return false; }
RunSummary run_mpi(const Spec& spec, const RunOptions& options) { return run_threads(spec, options); }

#endif

}  // namespace frictionlab::sweep
