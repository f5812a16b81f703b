// The team of threads that runs a run's steps in one parallel region (Simulation::grain_steps):
// where its members meet, and how they share the work blocks (threads.hpp) between them.
//
// Each thread takes a contiguous share of whole blocks, kept from one region to the next
// (BlockShares) and moved a block at a time towards the faster thread: this project's VM's two
// vCPUs run at different speeds, and on equal shares one thread waited up to a quarter of the
// other's pair stage at a barrier (bench/JOURNAL.md). The blocks, not the shares, fix every sum,
// so no result depends on them (Run.ResultsDoNotDependOnTheThreadsShares).
#pragma once

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "backoff_barrier.hpp"
#include "require.hpp"
#include "threads.hpp"

namespace saltation {

// The threads' shares of the work blocks, kept between parallel regions: thread t takes blocks
// [edges[t], edges[t + 1]), edges[0] = 0, edges.back() = the block count, each share at least
// one block.
class BlockShares {
 public:
  const std::vector<std::size_t>& edges() const { return edges_; }
  // Shares set from outside (tests skew them); throws std::invalid_argument for edges that do
  // not cut `blocks` blocks into shares of at least one.
  void set(const std::vector<std::size_t>& edges, std::size_t blocks) {
    require(edges.size() >= 2, "share_blocks: the number of edges", static_cast<double>(edges.size()), "2 or more");
    require(edges.front() == 0, "share_blocks: edges[0]", static_cast<double>(edges.front()), "0");
    require(edges.back() == blocks, "share_blocks: the last edge", static_cast<double>(edges.back()),
            "the work block count, " + std::to_string(blocks));
    for (std::size_t k = 1; k < edges.size(); ++k)
      require(edges[k] > edges[k - 1], "share_blocks: edges[" + std::to_string(k) + "]", static_cast<double>(edges[k]),
              "above edges[" + std::to_string(k - 1) + "] = " + std::to_string(edges[k - 1]) + " (a share of at least one block)");
    edges_ = edges;
  }
  // Equal shares, unless the shares already fit a team of this size and this many blocks.
  void fit(std::size_t team, std::size_t blocks) {
    if (edges_.size() == team + 1 && edges_.back() == blocks) return;
    edges_.resize(team + 1);
    for (std::size_t k = 0; k <= team; ++k) edges_[k] = blocks * k / team;
  }
  // The shares a team leaves behind for the next region (TeamMember::leave).
  void keep(const std::vector<std::size_t>& edges) { edges_ = edges; }

 private:
  std::vector<std::size_t> edges_;
};

// One thread of the team, inside the region: its share of the grains, the barrier where the team
// meets, and its part in moving the shares. Every thread computes the same edges from the same
// timings, so all agree on the shares without talking.
class TeamMember {
 public:
  // Called by every thread of the region (or outside one, as a team of one thread).
  TeamMember(BlockShares& shares, BackoffBarrier& barrier, std::size_t grains)
      : shares_(shares), barrier_(barrier), grains_(grains), team_(omp_get_num_threads()),
        thread_(static_cast<std::size_t>(omp_get_thread_num())) {
    // One thread has nothing to balance: no copies and no clock (step() comes here every step),
    // and it leaves the team's shares as they were, for when the team is back (team_size.hpp).
    balancing_ = team_ > 1;
    if (balancing_) {
#pragma omp single
      shares_.fit(static_cast<std::size_t>(team_), work_blocks(grains_));
      edges_ = shares_.edges(), spent_.assign(static_cast<std::size_t>(team_), 0.0);
    }
    own_barrier_ = team_ > 1 && team_ <= processors();
    take_share();
  }

  int team() const { return team_; }
  std::size_t thread() const { return thread_; }
  // This thread's grains [begin, end): whole work blocks of its share.
  std::size_t begin() const { return begin_; }
  std::size_t end() const { return end_; }

  // Where the threads meet: at the backing-off barrier while the team has no more threads than
  // the process has CPUs, at the OpenMP one when it has more, where even a short spin holds a core
  // that the thread it waits for needs (10x slower, bench/JOURNAL.md).
  void meet() {
    if (own_barrier_) {
      barrier_.wait(static_cast<unsigned>(team_));
    } else {
#pragma omp barrier
    }
  }

  // work(), with its wall time in `seconds` when the shares are balanced (the pair stage: the
  // part of a step that the shares divide).
  template <class Work>
  auto timed(double& seconds, Work work) {
    using clock = std::chrono::steady_clock;
    const clock::time_point from = balancing_ ? clock::now() : clock::time_point{};
    auto result = work();
    if (balancing_) seconds = std::chrono::duration<double>(clock::now() - from).count();
    return result;
  }

  // After the team has met at the end of step `steps_done`: every thread's timed seconds
  // (seconds_of(k) for thread k) added up, and every `rebalance_every` steps each edge between
  // two neighbouring shares moved by one block towards the thread whose stages took longer, if
  // the difference is more than a block's worth.
  template <class SecondsOf>
  void balance(std::uint64_t steps_done, SecondsOf seconds_of) {
    if (!balancing_) return;
    for (std::size_t k = 0; k < static_cast<std::size_t>(team_); ++k) spent_[k] += seconds_of(k);
    if (steps_done % rebalance_every == 0) rebalance();
  }

  // At the end of the region: the shares kept for the next one (by one thread; the others' copies
  // are the same).
  void leave() {
    if (balancing_ && thread_ == 0) shares_.keep(edges_);
  }

 private:
  static constexpr std::uint64_t rebalance_every = 64;

  void take_share() {
    if (!balancing_) {
      begin_ = 0, end_ = grains_;
      return;
    }
    begin_ = std::min(grains_, edges_[thread_] * work_block), end_ = std::min(grains_, edges_[thread_ + 1] * work_block);
  }
  void rebalance() {
    std::vector<std::size_t>& edges = edges_;
    for (std::size_t k = 1; k < static_cast<std::size_t>(team_); ++k) {
      const double left = spent_[k - 1], right = spent_[k];
      const auto left_blocks = static_cast<double>(edges[k] - edges[k - 1]), right_blocks = static_cast<double>(edges[k + 1] - edges[k]);
      if (left > right + left / left_blocks && edges[k] - edges[k - 1] > 1) --edges[k];
      else if (right > left + right / right_blocks && edges[k + 1] - edges[k] > 1) ++edges[k];
    }
    std::fill(spent_.begin(), spent_.end(), 0.0);
    take_share();
  }

  BlockShares& shares_;
  BackoffBarrier& barrier_;
  std::size_t grains_;
  int team_;
  std::size_t thread_;
  bool balancing_ = false;
  bool own_barrier_ = false;
  std::vector<std::size_t> edges_;  // this thread's copy of the shares while balancing
  std::vector<double> spent_;       // each thread's timed seconds since the last rebalance
  std::size_t begin_ = 0, end_ = 0;
};

}  // namespace saltation
