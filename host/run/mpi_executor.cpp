// The MPI side of wmaze-mpi: rank 0 hands the trials out one at a time to the other ranks as they become free
// (its own threads take trials from the same counter), and every result comes back to it. Messages are the
// trial engine's (a cell's spec and a trial number out, the trial's record back), so the results are the
// single-process run's, byte for byte.
#include "mpi_executor.hpp"

#include <mpi.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "progress.hpp"
#include "trial_engine.hpp"

namespace wmaze::app {

namespace {

// Messages: a worker says it is ready (once), then sends each result; rank 0 sends work or quit.
enum Tag : int { kReady = 1, kResult = 2, kError = 3, kWork = 4, kQuit = 5 };

void send_text(const std::string& text, int to, int tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// Sends that do not wait for the receiver: a message above the eager limit (a trial's record, a cell's spec) would
// otherwise hold the sender, spinning, until the other rank is done with its trial and looks for it.
class Outbox {
 public:
  Outbox() = default;
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;
  ~Outbox() { flush(); }
  void send(std::string text, int to, int tag) {
    sweep();
    pending_.push_back({MPI_REQUEST_NULL, std::make_unique<std::string>(std::move(text))});
    Pending& p = pending_.back();
    MPI_Isend(p.text->data(), static_cast<int>(p.text->size()), MPI_CHAR, to, tag, MPI_COMM_WORLD, &p.request);
  }
  // Forgets the sends that are done (and lets MPI move the others on).
  void sweep() {
    while (!pending_.empty()) {
      int done = 0;
      MPI_Test(&pending_.front().request, &done, MPI_STATUS_IGNORE);
      if (done == 0) break;
      pending_.pop_front();
    }
  }
  void flush() {
    for (Pending& p : pending_) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
    pending_.clear();
  }

 private:
  struct Pending {
    MPI_Request request;
    std::unique_ptr<std::string> text;  // stays put while MPI reads it
  };
  std::deque<Pending> pending_;
};

std::string receive_text(const MPI_Status& status) {
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  std::string text(static_cast<std::size_t>(count), '\0');
  MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return text;
}

// Waits for a message without spinning a core (Open MPI's blocking receive polls at full speed, which would take
// the core of the rank's own computing on a small machine).
MPI_Status wait_for_message(int from, Outbox& outbox) {
  for (;;) {
    int flag = 0;
    MPI_Status status{};
    MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (flag != 0) return status;
    outbox.sweep();
    ::usleep(300);
  }
}

}  // namespace

// Rank 0: its own threads take units from the same counter as the ranks.
class MpiExecutor final : public UnitExecutor {
 public:
  explicit MpiExecutor(int ranks) : ranks_(ranks) {}

  void execute(const std::vector<nlohmann::json>& cells, const std::vector<Unit>& todo, int threads,
               const std::function<void(std::size_t)>& local,
               const std::function<void(std::size_t, const std::string&)>& done,
               const std::function<bool()>& stopping) override {
    Round round(cells, todo, done, stopping);
    std::atomic<int> local_running{threads};
    const auto worker = [&] {
      try {
        while (const auto i = round.take()) {
          local(*i);
          ++ran_here_;
        }
      } catch (...) {
        round.fail(std::current_exception());
      }
      --local_running;
    };
    std::vector<std::jthread> pool;
    for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
    std::vector<std::deque<std::size_t>> outstanding(static_cast<std::size_t>(ranks_));
    for (;;) {
      hand_out(round, outstanding);
      bool busy = local_running.load() > 0;
      for (int r = 1; r < ranks_; ++r) busy = busy || !outstanding[static_cast<std::size_t>(r)].empty();
      if (!busy) break;
      if (ranks_ == 1) {  // nothing to listen to: the threads here do all the work
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
        continue;
      }
      int flag = 0;
      MPI_Status status{};
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag == 0) {
        outbox_.sweep();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      receive(round, status, outstanding);
    }
    pool.clear();
    if (round.error) std::rethrow_exception(round.error);
  }

  // Every rank has said it is ready (before the first unit) and is told to quit at the end.
  void start() {
    ready_.assign(static_cast<std::size_t>(ranks_), false);
    ran_by_.assign(static_cast<std::size_t>(ranks_), 0);
  }
  [[nodiscard]] bool ran_any() const {
    std::size_t n = ran_here_.load();
    for (const std::size_t k : ran_by_) n += k;
    return n > 0;
  }
  // "rank 0 412, rank 1 488": who ran how many trials.
  [[nodiscard]] std::string shares() const {
    std::string text = "rank 0 " + std::to_string(ran_here_.load());
    for (int r = 1; r < ranks_; ++r) text += ", rank " + std::to_string(r) + " " + std::to_string(ran_by_[static_cast<std::size_t>(r)]);
    return text;
  }
  void quit() {
    outbox_.flush();
    for (int r = 1; r < ranks_; ++r) send_text("", r, kQuit);
  }

 private:
  // One call of execute: the units not yet handed out, and the first error of any thread or rank.
  struct Round {
    Round(const std::vector<nlohmann::json>& c, const std::vector<Unit>& t,
          const std::function<void(std::size_t, const std::string&)>& d, const std::function<bool()>& s)
        : cells(c), todo(t), done(d), stopping(s) {}
    const std::vector<nlohmann::json>& cells;
    const std::vector<Unit>& todo;
    const std::function<void(std::size_t, const std::string&)>& done;
    const std::function<bool()>& stopping;
    std::mutex next_mutex;
    std::size_t next = 0;
    std::mutex done_mutex;  // done() and error
    std::exception_ptr error;

    std::optional<std::size_t> take() {
      const std::scoped_lock lock(next_mutex);
      if (next >= todo.size() || stopping()) return std::nullopt;
      return next++;
    }
    // Keeps the first error and hands out nothing more.
    void fail(std::exception_ptr e) {
      {
        const std::scoped_lock lock(done_mutex);
        if (!error) error = std::move(e);
      }
      const std::scoped_lock lock_next(next_mutex);
      next = todo.size();
    }
    void finished(std::size_t i, const std::string& text) {
      const std::scoped_lock lock(done_mutex);
      try {
        done(i, text);
      } catch (...) {
        if (!error) error = std::current_exception();
      }
    }
  };

  // Each rank holds up to kDepth units (one running, the next already in its queue), so that it never waits
  // for this loop, which can then look for messages only every millisecond.
  void hand_out(Round& round, std::vector<std::deque<std::size_t>>& outstanding) {
    constexpr std::size_t kDepth = 2;
    for (int r = 1; r < ranks_; ++r) {
      auto& mine = outstanding[static_cast<std::size_t>(r)];
      while (ready_[static_cast<std::size_t>(r)] && mine.size() < kDepth) {
        const auto i = round.take();
        if (!i) break;
        const Unit& u = round.todo[*i];
        outbox_.send(
            nlohmann::json{{"spec", round.cells[static_cast<std::size_t>(u.cell)]}, {"cell", u.cell}, {"trial", u.trial}}.dump(),
            r, kWork);
        mine.push_back(*i);
      }
    }
  }

  // A rank's message: ready, the result of its oldest unit, or its error.
  void receive(Round& round, const MPI_Status& status, std::vector<std::deque<std::size_t>>& outstanding) {
    const std::string text = receive_text(status);
    const auto r = static_cast<std::size_t>(status.MPI_SOURCE);
    ready_[r] = true;
    auto& mine = outstanding[r];
    if (status.MPI_TAG == kResult && !mine.empty()) {
      const std::size_t i = mine.front();  // a rank runs its units in the order it got them
      mine.pop_front();
      ++ran_by_[r];
      round.finished(i, text);
    } else if (status.MPI_TAG == kError) {
      if (!mine.empty()) mine.pop_front();
      round.fail(std::make_exception_ptr(std::runtime_error("rank " + std::to_string(r) + ": " + text)));
    }
  }

  int ranks_;
  Outbox outbox_;
  std::vector<bool> ready_;
  std::vector<std::size_t> ran_by_;
  std::atomic<std::size_t> ran_here_{0};
};

int run_mpi_worker() {
  ProgressBar::set_quiet(true);  // rank 0 shows the progress of all
  PreparedCache cache;
  Outbox outbox;
  send_text("", 0, kReady);
  for (;;) {
    const MPI_Status status = wait_for_message(0, outbox);
    const std::string text = receive_text(status);
    if (status.MPI_TAG == kQuit) return 0;
    try {
      const nlohmann::json work = nlohmann::json::parse(text);
      outbox.send(run_unit_from_spec(work.at("spec"), work.at("cell").get<int>(),
                                                 work.at("trial").get<int>(), cache),
                  0, kResult);
    } catch (const std::exception& e) {
      outbox.send(e.what(), 0, kError);
    }
  }
}


MpiRoot::MpiRoot(int ranks) : executor_(std::make_shared<MpiExecutor>(ranks)) {
  executor_->start();
  set_unit_executor(executor_);
}

MpiRoot::~MpiRoot() {
  if (!finished_) finish();
}

void MpiRoot::finish() {
  finished_ = true;
  executor_->quit();
  set_unit_executor(nullptr);
}

bool MpiRoot::ran_any() const { return executor_->ran_any(); }

std::string MpiRoot::shares() const { return executor_->shares(); }

}  // namespace wmaze::app
