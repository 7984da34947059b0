// GraspEvaluator component: GraspCandidates -> GraspResults (paper §III), one candidate at a time
// with the evaluator of plan(). Several workers share a request's candidates by rendezvous hashing:
// candidate c of request r belongs to the live worker w with the largest hash(r, g(c), w), g(c) the
// first candidate of c's run of neighbours with the same approach (the d_back variants: the
// executor reuses their approach: split, 2 workers spent 10 % more CPU, measured). A worker is
// live for r while its announcements on kTopicEvaluatorStatus (every heartbeat_ms, one per request
// it holds) are younger than worker_lease_ms. When a worker dies or freezes its announcements stop,
// the survivors' hashes move its unfinished candidates to them; every worker also reads
// GraspResults and skips candidates already answered. A worker whose own share is done helps: it
// takes, from the end of the list, the unanswered candidates for which it ranks second (so helpers
// never collide and the last worker is not waited for). Evaluation is therefore at-least-once (a
// frozen worker that wakes up, or an owner meeting its helper, may repeat one) and the collector
// deduplicates.
// A reliable writer that dies cannot repair: a killed worker's last result may reach some readers
// and not others (seen: the evaluators, not the collector; they never redid it and the request
// never completed). So every worker keeps the results it received from others (not its own, whose
// writer lives) for recent_window() = 2 leases, also after its job finished, and when a peer's
// liveness ("*") lapses it publishes again those received within that window (16 per sample).
// GraspResults carry no producer (header.frame_id stays the geometry's frame), so a lapse also
// repeats live peers' recent results: duplicates the collector drops.

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <condition_variable>
#include <deque>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include <medial_grasp_interfaces/msg/GraspCandidatesPubSubTypes.h>
#include <medial_grasp_interfaces/msg/GraspResultsPubSubTypes.h>
#include <medial_grasp_interfaces/msg/ObjectRequestPubSubTypes.h>
#include <medial_grasp_interfaces/msg/PlannerStatusPubSubTypes.h>

#include "../evaluator.hpp"
#include "../stages.hpp"
#include "component_common.hpp"
#include "component_failure.hpp"
#include "medial_grasp/interfaces/typed_publisher.hpp"
#include "medial_grasp/interfaces/typed_subscriber.hpp"
#include "medial_grasp/interfaces/write_retry.hpp"

namespace medial_grasp::components {
namespace {

namespace msg = medial_grasp_interfaces::msg;
using Clock = std::chrono::steady_clock;

std::uint64_t fnv1a(const std::string& s, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::uint64_t mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

// A result received on GraspResults (or, with `own`, published here: then `result` is empty).
struct ReceivedResult {
  Clock::time_point received;
  bool own = false;
  msg::GraspResult result;
};

// The recent results of one request, by candidate id.
struct RecentResults {
  MessageHeader header;
  std::map<std::uint32_t, ReceivedResult> by_candidate;
};

// For each candidate, the index of the first one of its run of neighbours that share its approach
// (approach direction, target, roll and preshape; d_back may differ).
std::vector<std::uint32_t> approach_groups(const std::vector<GraspCandidate>& candidates) {
  std::vector<std::uint32_t> group(candidates.size());
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    const bool same = c > 0 && candidates[c].approach_O == candidates[c - 1].approach_O &&
                      candidates[c].target_O == candidates[c - 1].target_O &&
                      candidates[c].roll == candidates[c - 1].roll && candidates[c].preshape == candidates[c - 1].preshape;
    group[c] = same ? group[c - 1] : static_cast<std::uint32_t>(c);
  }
  return group;
}

// A request's object, hand and evaluator, loaded once.
struct LoadedObject {
  Status status;
  std::unique_ptr<detail::LoadedPlan> loaded;
  std::unique_ptr<detail::CandidateEvaluator> evaluator;
};

struct Job {
  PlanRequest request;
  CandidateList list;
  std::vector<char> done;
  std::size_t remaining = 0;
  std::uint32_t evaluated_here = 0;
  std::uint64_t request_hash = 0;
  // The first candidate of each one's run of neighbours with the same approach (Pd, Pt, roll,
  // preshape): they differ in d_back only, and the executor reuses the approach of the previous
  // candidate, so a run is assigned to one worker as a whole.
  std::vector<std::uint32_t> approach_group;
  // Work starts after two heartbeats, so that the peers working on the request are known, or
  // earlier once every live evaluator has announced the request (peers_ready_locked).
  Clock::time_point start_after;
  // The object is loaded (and the request announced) as soon as the job exists, during that wait.
  bool load_tried = false;
  Status load_status;
  // Loaded lazily on the work thread.
  std::unique_ptr<detail::LoadedPlan> loaded;
  std::unique_ptr<detail::CandidateEvaluator> evaluator;
};

class GraspEvaluator final : public Component {
 public:
  explicit GraspEvaluator(const ComponentOptions& options)
      : options_(options), worker_id_(unique_instance_id(options.instance.empty() ? "evaluator" : options.instance)) {}
  ~GraspEvaluator() override { stop(); }

  const char* name() const override { return "grasp_evaluator"; }

  std::vector<TopicInfo> topics() const override {
    return {{dds::kTopicObjectRequest, ros_type("ObjectRequest"), dds::QosProfile::kRequests, false},
            {dds::kTopicGraspCandidates, ros_type("GraspCandidates"), dds::QosProfile::kLargeSamples, false},
            {dds::kTopicGraspResults, ros_type("GraspResults"), dds::QosProfile::kResults, false},
            {dds::kTopicGraspResults, ros_type("GraspResults"), dds::QosProfile::kResults, true},
            {kTopicEvaluatorStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, false},
            {kTopicEvaluatorStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, true},
            {dds::kTopicPlannerStatus, ros_type("PlannerStatus"), dds::QosProfile::kStatus, true}};
  }

  Status start() override {
    Status s = options_.validate();
    if (!s.ok()) return s;
    try {
      participant_ = shared_participant(options_);
      results_out_ = std::make_unique<dds::TypedPublisher<msg::GraspResultsPubSubType>>(
          *participant_, dds::kTopicGraspResults, dds::QosProfile::kResults);
      heartbeat_out_ = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(
          *participant_, kTopicEvaluatorStatus, dds::QosProfile::kStatus);
      status_out_ = std::make_unique<dds::TypedPublisher<msg::PlannerStatusPubSubType>>(
          *participant_, dds::kTopicPlannerStatus, dds::QosProfile::kStatus);
      running_ = true;
      started_at_ = Clock::now();
      requests_in_ = std::make_unique<dds::TypedSubscriber<msg::ObjectRequestPubSubType>>(
          *participant_, dds::kTopicObjectRequest, dds::QosProfile::kRequests,
          [this](const msg::ObjectRequest& m) { on_request(m); });
      results_in_ = std::make_unique<dds::TypedSubscriber<msg::GraspResultsPubSubType>>(
          *participant_, dds::kTopicGraspResults, dds::QosProfile::kResults,
          [this](const msg::GraspResults& m) { on_results(m); });
      heartbeat_in_ = std::make_unique<dds::TypedSubscriber<msg::PlannerStatusPubSubType>>(
          *participant_, kTopicEvaluatorStatus, dds::QosProfile::kStatus,
          [this](const msg::PlannerStatus& m) { on_heartbeat(m); });
      candidates_in_ = std::make_unique<dds::TypedSubscriber<msg::GraspCandidatesPubSubType>>(
          *participant_, dds::kTopicGraspCandidates, dds::QosProfile::kLargeSamples,
          [this](const msg::GraspCandidates& m) { on_candidates(m); });
      worker_ = std::thread([this] { work(); });
      heartbeat_ = std::thread([this] { beat(); });
      lease_watch_ = std::thread([this] { watch_leases(); });
    } catch (const std::exception& e) {
      stop();
      return Status(StatusCode::kInternal, std::string(name()) + ": " + e.what());
    }
    return Status();
  }

  void stop() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      running_ = false;
    }
    cv_.notify_all();
    cv_beat_.notify_all();
    cv_lease_.notify_all();
    if (worker_.joinable()) worker_.join();
    if (heartbeat_.joinable()) heartbeat_.join();
    if (lease_watch_.joinable()) lease_watch_.join();
    candidates_in_.reset();
    heartbeat_in_.reset();
    results_in_.reset();
    requests_in_.reset();
    status_out_.reset();
    heartbeat_out_.reset();
    results_out_.reset();
    participant_.reset();
  }

 private:
  // ---- DDS callbacks (Fast DDS threads): bookkeeping only -----------------------------------

  void on_request(const msg::ObjectRequest& m) {
    PlanRequest request;
    if (Status s = request_from_message(m, &request); !s.ok()) {
      return log_warning(name(), "ObjectRequest dropped: " + s.to_string());  // The sampler reports it.
    }
    std::lock_guard<std::mutex> lock(mutex_);
    cache_.put(request);
    // Load the object while the sampler and the analyzer work on it (the candidates come later).
    if (jobs_.count(request.header.request_id) == 0 && finished_.count(request.header.request_id) == 0) {
      to_preload_.push_back(request.header.request_id);
      if (to_preload_.size() > kMaxPreloaded) to_preload_.pop_front();
    }
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
      if (it->first.request_id == request.header.request_id) {
        add_job_locked(request, std::move(it->second));
        pending_.erase(it);
        break;
      }
    }
    cv_.notify_all();
  }

  void on_candidates(const msg::GraspCandidates& m) {
    MessageHeader header;
    CandidateList list;
    if (Status s = candidates_from_message(m, &header, &list); !s.ok()) {
      return log_warning(name(), "GraspCandidates dropped: " + s.to_string());  // The collector reports it.
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string& id = header.request_id;
    if (jobs_.count(id) != 0 || finished_.count(id) != 0) return;
    const PlanRequest* request = cache_.find(id);
    if (request == nullptr) {
      // Candidates of a request this worker never saw (it joined later): not ours to evaluate.
      pending_.emplace_back(header, std::move(list));
      if (pending_.size() > 4) pending_.pop_front();
      return;
    }
    add_job_locked(*request, std::move(list));
    cv_.notify_all();
  }

  void on_results(const msg::GraspResults& m) {
    MessageHeader header;
    if (Status s = header_from_message(m.header(), &header); !s.ok()) {
      return log_warning(name(), "GraspResults dropped: " + s.to_string());  // The collector reports it.
    }
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = jobs_.find(header.request_id);
    if (it == jobs_.end() && finished_.count(header.request_id) == 0) return;
    remember_results_locked(header, m);
    if (it == jobs_.end()) return;
    Job& job = *it->second;
    for (const msg::GraspResult& r : m.results()) mark_done_locked(job, r.candidate_id());
    finish_if_done_locked(header.request_id);
    cv_.notify_all();
  }

  void on_heartbeat(const msg::PlannerStatus& m) {
    PlannerStatusInfo info;
    if (Status s = status_from_message(m, &info); !s.ok()) {
      return log_warning(name(), "PlannerStatus heartbeat dropped: " + s.to_string());
    }
    if (info.header.frame_id == worker_id_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (info.state == PlannerState::kRunning) {
      peers_[info.header.request_id][info.header.frame_id] = Clock::now();
      lapsed_[info.header.request_id].erase(info.header.frame_id);  // Back (a frozen one woke up).
    } else {
      peers_[info.header.request_id].erase(info.header.frame_id);  // Leaving cleanly.
    }
    cv_.notify_all();
  }

  // ---- State (mutex_ held) ------------------------------------------------------------------

  void add_job_locked(const PlanRequest& request, CandidateList list) {
    auto job = std::make_shared<Job>();
    job->request = request;
    job->list = std::move(list);
    job->done.assign(job->list.candidates.size(), 0);
    job->remaining = job->list.candidates.size();
    job->request_hash = fnv1a(request.header.request_id);
    job->approach_group = approach_groups(job->list.candidates);
    job->start_after = Clock::now() + std::chrono::milliseconds(2 * options_.heartbeat_ms);
    const std::string id = request.header.request_id;
    if (job->remaining == 0) {
      remember_finished_locked(id);
      return;
    }
    jobs_[id] = job;
    job_order_.push_back(id);
  }

  void mark_done_locked(Job& job, std::uint32_t candidate_id) {
    if (candidate_id < job.done.size() && !job.done[candidate_id]) {
      job.done[candidate_id] = 1;
      --job.remaining;
    }
  }

  // Keeps the results of `m` not published here, each with the time it was first received, for
  // republish_recent_locked(); forgets those older than recent_window().
  void remember_results_locked(const MessageHeader& header, const msg::GraspResults& m) {
    const auto now = Clock::now();
    forget_old_results_locked(now);
    RecentResults& recent = recent_[header.request_id];
    recent.header = header;
    for (const msg::GraspResult& r : m.results()) {
      // emplace: a result already known (or published here) keeps its first time.
      recent.by_candidate.emplace(r.candidate_id(), ReceivedResult{now, false, r});
    }
  }

  void forget_old_results_locked(Clock::time_point now) {
    for (auto it = recent_.begin(); it != recent_.end();) {
      auto& by_candidate = it->second.by_candidate;
      for (auto r = by_candidate.begin(); r != by_candidate.end();) {
        r = now - r->second.received > recent_window() ? by_candidate.erase(r) : std::next(r);
      }
      it = by_candidate.empty() ? recent_.erase(it) : std::next(it);
    }
  }

  // How long received results are kept for a peer's lapse: a peer's last write precedes its last
  // heartbeat by at most a heartbeat, and its lapse is seen one lease after that beat; the second
  // lease covers the writes a dead writer had not yet repaired (its heartbeat period is 100 ms).
  std::chrono::milliseconds recent_window() const { return std::chrono::milliseconds(2 * options_.worker_lease_ms); }

  // Queues for the work thread the results received from others within recent_window() (the
  // lapsed peer's last writes may not have reached every reader), in GraspResults of at most
  // kRepublishBatch results of one request. Returns how many results were queued.
  std::size_t republish_recent_locked(Clock::time_point now) {
    constexpr std::size_t kRepublishBatch = 16;
    forget_old_results_locked(now);
    std::size_t n = 0;
    for (const auto& [request_id, recent] : recent_) {
      bool batch_open = false;
      for (const auto& [candidate, r] : recent.by_candidate) {
        if (r.own) continue;
        if (!batch_open || republish_.back().results().size() >= kRepublishBatch) {
          batch_open = true;
          republish_.emplace_back();
          header_to_message(recent.header, &republish_.back().header());
        }
        republish_.back().results().push_back(r.result);
        ++n;
      }
    }
    return n;
  }

  void remember_finished_locked(const std::string& id) {
    finished_.insert(id);
    finished_order_.push_back(id);
    while (finished_order_.size() > 256) {
      finished_.erase(finished_order_.front());
      finished_order_.pop_front();
    }
  }

  void finish_if_done_locked(const std::string& id) {
    auto it = jobs_.find(id);
    if (it == jobs_.end() || it->second->remaining > 0) return;
    jobs_.erase(it);
    job_order_.erase(std::remove(job_order_.begin(), job_order_.end(), id), job_order_.end());
    peers_.erase(id);
    lapsed_.erase(id);
    remember_finished_locked(id);
  }

  // The owner of candidate c of `job` among the live workers (this one included).
  bool mine_locked(const Job& job, std::uint32_t c, Clock::time_point now) const {
    const std::uint64_t key = mix(job.request_hash ^ mix(job.approach_group[c]));
    const std::uint64_t own = mix(key ^ own_hash_);
    const auto it = peers_.find(job.request.header.request_id);
    if (it == peers_.end()) return true;
    const auto lease = std::chrono::milliseconds(options_.worker_lease_ms);
    for (const auto& [peer, heard] : it->second) {
      if (now - heard > lease) continue;
      const std::uint64_t h = mix(key ^ fnv1a(peer));
      if (h > own || (h == own && peer > worker_id_)) return false;
    }
    return true;
  }

  // How many live peers rank above this worker for candidate c of `job` (0: it is the owner, 1: the
  // runner-up), by the rendezvous hash of mine_locked().
  int rank_locked(const Job& job, std::uint32_t c, Clock::time_point now) const {
    const std::uint64_t key = mix(job.request_hash ^ mix(job.approach_group[c]));
    const std::uint64_t own = mix(key ^ own_hash_);
    const auto it = peers_.find(job.request.header.request_id);
    if (it == peers_.end()) return 0;
    const auto lease = std::chrono::milliseconds(options_.worker_lease_ms);
    int above = 0;
    for (const auto& [peer, heard] : it->second) {
      if (now - heard > lease) continue;
      const std::uint64_t h = mix(key ^ fnv1a(peer));
      if (h > own || (h == own && peer > worker_id_)) ++above;
    }
    return above;
  }

  // True when this worker has listened for two heartbeats and every evaluator alive (announced on
  // "*" within the lease) has announced `job`'s request: the assignment is then settled.
  bool peers_ready_locked(const Job& job, Clock::time_point now) const {
    if (now < started_at_ + std::chrono::milliseconds(2 * options_.heartbeat_ms)) return false;
    const auto lease = std::chrono::milliseconds(options_.worker_lease_ms);
    const auto alive = peers_.find("*");
    const auto holding = peers_.find(job.request.header.request_id);
    if (alive == peers_.end()) return true;
    for (const auto& [peer, heard] : alive->second) {
      if (now - heard > lease) continue;
      if (holding == peers_.end() || holding->second.count(peer) == 0) return false;
    }
    return true;
  }

  // ---- Work thread --------------------------------------------------------------------------

  void work() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (running_) {
      std::shared_ptr<Job> job;
      std::uint32_t candidate = 0;
      const auto now = Clock::now();
      std::shared_ptr<Job> to_load;
      for (const std::string& id : job_order_) {
        if (!jobs_.at(id)->load_tried) to_load = jobs_.at(id);
        if (to_load) break;
      }
      if (!republish_.empty()) {
        // A peer lapsed (report_lapses_locked()): its last results may have reached only some
        // readers (the collector deduplicates what it already has).
        msg::GraspResults out = std::move(republish_.front());
        republish_.pop_front();
        out.header().seq(++seq_);
        lock.unlock();
        const Status s = publish_results(out);
        lock.lock();
        if (!s.ok() && running_) log_warning(name(), "cannot publish results again: " + s.to_string());
        continue;
      }
      if (to_load) {
        // A new job: tell the peers at once that this worker holds it, then load its object while
        // they announce themselves.
        to_load->load_tried = true;
        PlannerStatusInfo hello;
        hello.header.request_id = to_load->request.header.request_id;
        hello.header.frame_id = worker_id_;
        hello.header.seq = ++seq_;
        hello.state = PlannerState::kRunning;
        hello.stage = "evaluation";
        hello.candidates_generated = static_cast<std::uint32_t>(to_load->list.candidates.size());
        lock.unlock();
        msg::PlannerStatus m;
        status_to_message(hello, &m);
        heartbeat_out_->publish(m);
        const Status s = load(*to_load);
        lock.lock();
        to_load->load_status = s;
        continue;
      }
      for (const std::string& id : job_order_) {
        const auto& j = jobs_.at(id);
        if (now < j->start_after && !peers_ready_locked(*j, now)) continue;
        for (std::uint32_t c = 0; c < j->done.size(); ++c) {
          if (!j->done[c] && mine_locked(*j, c, now)) {
            job = j;
            candidate = c;
            break;
          }
        }
        if (job) break;
      }
      // Own share done: help a live owner from the end of its list (owners work upwards), only
      // with the candidates this worker is the runner-up for, so that helpers do not collide. At
      // most the candidate where owner and helper meet is evaluated twice (the collector keeps one).
      for (auto id = job_order_.begin(); !job && id != job_order_.end(); ++id) {
        const auto& j = jobs_.at(*id);
        if (now < j->start_after && !peers_ready_locked(*j, now)) continue;
        for (std::uint32_t c = static_cast<std::uint32_t>(j->done.size()); c-- > 0;) {
          if (!j->done[c] && rank_locked(*j, c, now) == 1) {
            job = j;
            candidate = c;
            break;
          }
        }
      }
      if (!job && !to_preload_.empty()) {
        const std::string id = to_preload_.front();
        to_preload_.pop_front();
        const PlanRequest* request = cache_.find(id);
        if (request == nullptr || jobs_.count(id) != 0 || preloaded_.count(id) != 0) continue;
        const PlanRequest copy = *request;
        lock.unlock();
        auto object = std::make_unique<LoadedObject>();
        object->status = load_object(copy, object.get());
        lock.lock();
        if (finished_.count(id) != 0) continue;
        preloaded_[id] = std::move(object);
        preloaded_order_.push_back(id);
        while (preloaded_order_.size() > kMaxPreloaded) {
          preloaded_.erase(preloaded_order_.front());
          preloaded_order_.pop_front();
        }
        continue;
      }
      if (!job && !outbox_.results().empty()) {
        lock.unlock();
        const Status s = flush_results();
        lock.lock();
        if (!s.ok() && running_) log_warning(name(), "cannot publish results: " + s.to_string());
        continue;
      }
      if (!job) {
        // Nothing of ours: wait for data, or for a peer's lease to lapse.
        cv_.wait_for(lock, std::chrono::milliseconds(std::max(10, options_.heartbeat_ms / 2)));
        continue;
      }
      lock.unlock();
      Status s = evaluate(*job, candidate);
      lock.lock();
      // Stopping while a write waited: leave the candidate to the others (no failure to report).
      if (s.code() == StatusCode::kCancelled && !running_) break;
      if (!s.ok()) {
        // The request cannot be evaluated here: report it and drop it.
        const std::string id = job->request.header.request_id;
        lock.unlock();
        fail(job->request.header, s);
        lock.lock();
        jobs_.erase(id);
        job_order_.erase(std::remove(job_order_.begin(), job_order_.end(), id), job_order_.end());
        remember_finished_locked(id);
        continue;
      }
      mark_done_locked(*job, candidate);
      ++job->evaluated_here;
      finish_if_done_locked(job->request.header.request_id);
    }
    // Stopping: what waits in the outbox goes out if it can (the peers redo it otherwise).
    lock.unlock();
    if (!outbox_.results().empty()) flush_results();
  }

  // Loads the job's object on first use, evaluates one candidate and queues its outcome for
  // publication (enqueue_result()).
  Status evaluate(Job& job, std::uint32_t c) {
    if (!job.load_status.ok()) return job.load_status;
    if (!job.evaluator) {
      Status s = load(job);
      if (!s.ok()) return s;
    }
    const MessageHeader& header = job.request.header;
    msg::GraspResult result;
    try {
      const GraspRecord g = job.evaluator->evaluate(job.list.candidates[c], 0);
      Status s = grasp_result_to_message(c, g, &result);
      if (!s.ok()) return s;
    } catch (const std::exception& e) {
      result = msg::GraspResult();
      result.candidate_id(c);
      result.status(static_cast<std::uint8_t>(StatusCode::kInternal));
      const std::string what = e.what();
      result.diagnostic(what.substr(0, 256));
    }
    if (options_.verbose) {
      std::fprintf(stderr, "%s: request %s candidate %u\n", worker_id_.c_str(), header.request_id.c_str(), c);
    }
    {
      // Published here: never published again for a lapsed peer (this writer repairs its own).
      std::lock_guard<std::mutex> lock(mutex_);
      RecentResults& recent = recent_[header.request_id];
      recent.header = job.request.header;
      recent.by_candidate[c] = ReceivedResult{Clock::now(), true, msg::GraspResult()};
    }
    return enqueue_result(header, std::move(result));
  }

  // Results go out in samples of up to kMaxBatch, at most kFlushInterval after the first of them
  // was evaluated, and whenever the work thread runs out of candidates: one write (and one wake-up
  // of every reader) per batch rather than per candidate. Unpublished results of a worker that
  // dies are redone by the others, like the candidates it had not reached. Work thread only.
  Status enqueue_result(const MessageHeader& request_header, msg::GraspResult result) {
    if (!outbox_.results().empty() && outbox_header_.request_id != request_header.request_id) {
      if (Status s = flush_results(); !s.ok()) return s;
    }
    if (outbox_.results().empty()) {
      outbox_header_ = request_header;
      outbox_since_ = Clock::now();
    }
    outbox_.results().push_back(std::move(result));
    if (outbox_.results().size() >= kMaxBatch || Clock::now() - outbox_since_ >= kFlushInterval) return flush_results();
    return Status();
  }

  Status flush_results() {
    if (outbox_.results().empty()) return Status();
    MessageHeader header = outbox_header_;
    header.seq = ++seq_;
    header_to_message(header, &outbox_.header());
    const Status s = publish_results(outbox_);
    outbox_.results().clear();
    return s;
  }

  // Publishes `out` on GraspResults.
  Status publish_results(const msg::GraspResults& out) {
    // A reliable KEEP_ALL history full of samples a slow or frozen reader has not acknowledged
    // refuses writes (until it catches up, or its participant lease of 3 s lapses): retry with
    // backoff; a write still refused after 15 s fails the request with a report (never dropped).
    dds::WriteRetryPolicy retry;
    retry.give_up_after = std::chrono::milliseconds(15000);
    return dds::publish_with_retry(*results_out_, out, retry, nullptr, [this] {
      std::lock_guard<std::mutex> lock(mutex_);
      return !running_;
    });
  }

  // The job's object: preloaded when its ObjectRequest came first, loaded here otherwise.
  Status load(Job& job) {
    std::unique_ptr<LoadedObject> object;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = preloaded_.find(job.request.header.request_id);
      if (it != preloaded_.end()) {
        object = std::move(it->second);
        preloaded_.erase(it);
        preloaded_order_.erase(std::remove(preloaded_order_.begin(), preloaded_order_.end(), job.request.header.request_id),
                               preloaded_order_.end());
      }
    }
    if (!object) {
      object = std::make_unique<LoadedObject>();
      object->status = load_object(job.request, object.get());
    }
    if (!object->status.ok()) return object->status;
    job.loaded = std::move(object->loaded);
    job.evaluator = std::move(object->evaluator);
    return Status();
  }

  // Loads the object, hand and evaluator of `request` into `out`.
  static Status load_object(const PlanRequest& request, LoadedObject* out) {
    const PlanOptions& options = request.options;
    auto loaded = std::make_unique<detail::LoadedPlan>();
    detail::InlineObject inline_object{request.mesh, request.warnings, request.has_inline_octomap ? &request.octomap : nullptr};
    PlanResult scratch;
    Status s = detail::load_stage(options, request.has_inline_mesh || request.has_inline_octomap ? &inline_object : nullptr, loaded.get(), &scratch);
    if (!s.ok()) return s;
    // The object properties the evaluator needs (centre of mass, max radius, support height): of
    // the mesh, or for OctoMaps of the map's samples, exactly as the sampling stage gives them.
    PlanOptions props_options = options;
    if (!loaded->in.map) props_options.planner = PlannerKind::kSurfaceNormal;
    SurfaceSamples props;
    s = detail::sampling_stage(props_options, *loaded, &props);
    if (!s.ok()) return s;
    detail::set_object_info(props, &scratch.object);
    s = detail::make_evaluator(loaded->hand, loaded->in.mesh, scratch.object, options, 1, &out->evaluator);
    if (!s.ok()) return s;
    out->loaded = std::move(loaded);
    return Status();
  }

  void fail(const MessageHeader& header, const Status& status) {
    publish_failure(name(), "evaluation", header, ++seq_, status, status_out_.get());
  }

  // ---- Lease thread -------------------------------------------------------------------------

  // Logs each peer whose lease lapsed while it held unfinished candidates of a job here (the
  // moment its candidates move to the live workers: mine_locked() no longer counts it) and wakes
  // the work thread. Returns when the next lease of a live peer lapses (max() when none).
  Clock::time_point report_lapses_locked() {
    const auto now = Clock::now();
    const auto lease = std::chrono::milliseconds(options_.worker_lease_ms);
    Clock::time_point next = Clock::time_point::max();
    bool lapsed = false;
    for (auto& [request_id, peers] : peers_) {
      if (request_id == "*") {
        // A peer's liveness: its last results may have reached only some readers.
        for (const auto& [peer, heard] : peers) {
          if (now - heard <= lease) {
            next = std::min(next, heard + lease + std::chrono::milliseconds(1));
            continue;
          }
          if (!lapsed_[request_id].insert(peer).second) continue;
          const std::size_t n = republish_recent_locked(now);
          if (n == 0) continue;
          lapsed = true;
          std::fprintf(stderr, "%s: worker %s lapsed: publishing again the %zu results received from others in the last "
                       "%lld ms\n", worker_id_.c_str(), peer.c_str(), n,
                       static_cast<long long>(recent_window().count()));
        }
        continue;
      }
      if (jobs_.count(request_id) == 0) continue;
      for (const auto& [peer, heard] : peers) {
        if (now - heard <= lease) {
          next = std::min(next, heard + lease + std::chrono::milliseconds(1));
          continue;
        }
        if (!lapsed_[request_id].insert(peer).second) continue;
        lapsed = true;
        const auto silent = std::chrono::duration_cast<std::chrono::milliseconds>(now - heard).count();
        const auto wall = std::chrono::duration_cast<std::chrono::milliseconds>(
                              std::chrono::system_clock::now().time_since_epoch()).count();
        std::fprintf(stderr, "%s: worker %s lapsed (silent %lld ms, lease %d ms): its candidates of request %s are "
                     "reassigned at %lld ms since epoch\n", worker_id_.c_str(), peer.c_str(),
                     static_cast<long long>(silent), options_.worker_lease_ms, request_id.c_str(),
                     static_cast<long long>(wall));
      }
    }
    if (lapsed) cv_.notify_all();
    return next;
  }

  // Reports each lapse when it happens (report_lapses_locked()), on a thread of its own that never
  // writes to DDS. A write can block for about a second after a reader died: a heartbeat write 41 ms
  // after an evaluator's SIGKILL took 968 ms (probably Fast DDS's shared-memory port health check,
  // 1 s by default). The heartbeat thread used to report lapses between its writes, so writes
  // blocked like this delayed the report of a killed peer (issue 9: 2.0 and 4.0 s after the kill;
  // with 1 s blocks injected into the survivors' beat writes, 5 of 6 reports came 1.94-1.98 s after
  // it, and 0.78-0.93 s with this thread).
  void watch_leases() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (running_) {
      // Until the next known lease lapses, and at most a heartbeat (new peers, new jobs: a lease
      // ends at least worker_lease_ms >= 2 heartbeat_ms after its first beat).
      const auto next_check = Clock::now() + std::chrono::milliseconds(options_.heartbeat_ms);
      cv_lease_.wait_until(lock, std::min(report_lapses_locked(), next_check), [&] { return !running_; });
    }
  }

  // ---- Heartbeat thread ---------------------------------------------------------------------

  void beat() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (running_) {
      std::vector<PlannerStatusInfo> beats;
      PlannerStatusInfo alive;
      alive.header.request_id = "*";
      alive.header.frame_id = worker_id_;
      alive.state = PlannerState::kRunning;
      alive.stage = "alive";
      beats.push_back(alive);
      for (const std::string& id : job_order_) {
        const Job& job = *jobs_.at(id);
        PlannerStatusInfo b = alive;
        b.header.request_id = id;
        b.stage = "evaluation";
        b.candidates_generated = static_cast<std::uint32_t>(job.list.candidates.size());
        b.candidates_evaluated = job.evaluated_here;
        beats.push_back(b);
      }
      lock.unlock();
      for (PlannerStatusInfo& b : beats) {
        b.header.seq = ++beat_seq_;
        msg::PlannerStatus m;
        status_to_message(b, &m);
        const Status published = heartbeat_out_->publish(m);  // KEEP_LAST: the next beat follows.
        if (!published.ok()) log_warning(name(), published.to_string());
      }
      lock.lock();
      const auto next_beat = Clock::now() + std::chrono::milliseconds(options_.heartbeat_ms);
      cv_beat_.wait_until(lock, next_beat, [&] { return !running_; });
    }
    // Leaving cleanly: the others need not wait for the lease.
    PlannerStatusInfo bye;
    bye.header.request_id = "*";
    bye.header.frame_id = worker_id_;
    bye.state = PlannerState::kIdle;
    bye.stage = "stopped";
    std::vector<std::string> ids(job_order_.begin(), job_order_.end());
    lock.unlock();
    ids.push_back("*");
    for (const std::string& id : ids) {
      bye.header.request_id = id;
      msg::PlannerStatus m;
      status_to_message(bye, &m);
      heartbeat_out_->publish(m);
    }
  }

  ComponentOptions options_;
  const std::string worker_id_;
  const std::uint64_t own_hash_ = fnv1a(worker_id_);
  std::shared_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::TypedPublisher<msg::GraspResultsPubSubType>> results_out_;
  std::unique_ptr<dds::TypedPublisher<msg::PlannerStatusPubSubType>> heartbeat_out_;
  std::unique_ptr<dds::TypedPublisher<msg::PlannerStatusPubSubType>> status_out_;
  std::unique_ptr<dds::TypedSubscriber<msg::ObjectRequestPubSubType>> requests_in_;
  std::unique_ptr<dds::TypedSubscriber<msg::GraspResultsPubSubType>> results_in_;
  std::unique_ptr<dds::TypedSubscriber<msg::PlannerStatusPubSubType>> heartbeat_in_;
  std::unique_ptr<dds::TypedSubscriber<msg::GraspCandidatesPubSubType>> candidates_in_;

  std::mutex mutex_;
  std::condition_variable cv_;
  std::condition_variable cv_beat_;
  std::condition_variable cv_lease_;
  bool running_ = false;
  Clock::time_point started_at_;
  RequestCache cache_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::vector<std::string> job_order_;
  std::deque<std::pair<MessageHeader, CandidateList>> pending_;
  // Results evaluated here and not yet published (work thread only; enqueue_result()).
  static constexpr std::size_t kMaxBatch = 8;
  static constexpr std::chrono::milliseconds kFlushInterval{20};
  msg::GraspResults outbox_;
  MessageHeader outbox_header_;
  Clock::time_point outbox_since_;
  // Requests whose object the work thread loads before their candidates arrive, and those loaded.
  static constexpr std::size_t kMaxPreloaded = 4;
  std::deque<std::string> to_preload_;
  std::map<std::string, std::unique_ptr<LoadedObject>> preloaded_;
  std::deque<std::string> preloaded_order_;
  std::map<std::string, std::map<std::string, Clock::time_point>> peers_;
  std::map<std::string, std::set<std::string>> lapsed_;  // Peers reported lapsed, per request.
  std::map<std::string, RecentResults> recent_;  // Per request, for a peer's lapse.
  std::deque<msg::GraspResults> republish_;       // Queued by the lease thread for the work thread.
  std::set<std::string> finished_;
  std::deque<std::string> finished_order_;
  std::atomic<std::uint64_t> seq_{0};
  std::uint64_t beat_seq_ = 0;
  std::thread worker_;
  std::thread heartbeat_;
  std::thread lease_watch_;
};

}  // namespace

std::unique_ptr<Component> make_grasp_evaluator(const ComponentOptions& options) {
  return std::make_unique<GraspEvaluator>(options);
}

}  // namespace medial_grasp::components
