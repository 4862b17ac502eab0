#include "server/session.h"

#include <algorithm>
#include <chrono>

#include "api/learner_json.h"
#include "api/world_spec.h"
#include "engine/experiment/experiment.h"
#include "engine/formats/prada_experiences.h"
#include "engine/formats/prada_symbols.h"
#include "engine/world/rules_world.h"

namespace rulelab::server {

namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

api::Json RngJson(const Rng& rng) {
  const auto& s = rng.state();
  return {s[0], s[1], s[2], s[3]};
}

Result<Rng::State> RngFromJson(const api::Json& j) {
  Rng::State s{};
  if (!j.is_array() || j.size() != 4) return Error::Internal("stored generator state is malformed");
  for (size_t i = 0; i < 4; ++i) {
    if (!j[i].is_number_unsigned()) return Error::Internal("stored generator state is malformed");
    s[i] = j[i].get<uint64_t>();
  }
  return s;
}

}  // namespace

api::Json ToJson(const HistoryRecord& r) {
  return {{"step", r.step},
          {"action", r.action},
          {"learn_ms", 1e3 * r.learn_seconds},
          {"step_ms", 1e3 * r.step_seconds},
          {"score", api::Number(r.score)},
          {"experiences_seen", r.experiences_seen},
          {"experiences_stored", r.experiences_stored},
          {"rules", r.rules},
          {"changed_rules", r.changed_rules},
          {"state_changed", r.state_changed}};
}

Result<HistoryRecord> HistoryRecordFromJson(const api::Json& j) {
  try {
    HistoryRecord r;
    r.step = j.at("step").get<int64_t>();
    r.action = j.at("action").get<std::string>();
    r.learn_seconds = j.at("learn_ms").get<double>() / 1e3;
    r.step_seconds = j.at("step_ms").get<double>() / 1e3;
    r.score = j.at("score").is_null() ? -INFINITY : j.at("score").get<double>();
    r.experiences_seen = j.at("experiences_seen").get<uint64_t>();
    r.experiences_stored = j.at("experiences_stored").get<size_t>();
    r.rules = j.at("rules").get<size_t>();
    r.changed_rules = j.at("changed_rules").get<std::vector<int>>();
    r.state_changed = j.at("state_changed").get<bool>();
    return r;
  } catch (const api::Json::exception& e) {
    return Error::Internal(std::string("stored history record is malformed: ") + e.what());
  }
}

Result<std::unique_ptr<Session>> Session::Create(std::string id, const api::SessionRequest& request, double created,
                                                 const SessionEnvironment& env) {
  std::unique_ptr<Session> s(new Session());
  s->id_ = std::move(id);
  s->request_ = request;
  s->created_ = created;
  s->env_ = env;
  s->agent_rng_.Seed(RunSeed(request.seed, 0));
  s->world_rng_.Seed(RunSeed(request.seed, 1));
  const api::WorldRequest& w = request.world;
  if (w.kind == "desk" || (w.kind == "rules" && !w.name.empty())) {
    const std::string spec = w.kind == "desk" ? "desk:" + w.scenario : "rules:" + env.data_dir + "/worlds/" + w.name;
    auto factory = api::ParseWorldSpec(spec);
    if (!factory.ok()) {
      const bool desk = w.kind == "desk";
      return Error::Semantic((desk ? "unknown scenario '" + w.scenario : "unknown world '" + w.name) + "'",
                             desk ? "world.scenario" : "world.name");
    }
    RULELAB_ASSIGN_OR_RETURN(s->world_, factory.value()());
  } else if (w.kind == "rules") {
    auto d = ParseRulesWorld(w.symbols, w.rules, w.state, "world");
    if (!d.ok()) return Error::InvalidArgument(d.error().message(), "world");
    d.value().noise = *ParseNoiseModel(w.noise);
    s->world_ = std::make_unique<RulesWorld>(std::move(d).value());
  } else {
    auto v = prada::ParseSymbols(w.symbols, "world.symbols");
    if (!v.ok()) return Error::InvalidArgument(v.error().message(), "world.symbols");
    s->vocabulary_ = std::make_shared<const Vocabulary>(std::move(v).value());
    if (w.experiences_json.is_array()) {
      auto e = api::ExperiencesFromJson(*s->vocabulary_, w.experiences_json, "world.experiences");
      if (!e.ok()) return e.error();
      s->data_ = std::move(e).value();
    } else {
      auto f = prada::ParseExperiences(*s->vocabulary_, w.experiences_text, "world.experiences");
      if (!f.ok()) return Error::InvalidArgument(f.error().message(), "world.experiences");
      s->data_ = std::move(f).value().experiences;
    }
    if (s->data_.empty()) return Error::InvalidArgument("world.experiences: no experiences", "world.experiences");
  }
  if (s->world_) {
    if (s->world_->state().objects().size() > env.limits.max_objects) {
      return Error::InvalidArgument("the world has " + std::to_string(s->world_->state().objects().size()) +
                                        " objects; the limit is " + std::to_string(env.limits.max_objects),
                                    "world");
    }
    // The learner keeps a reference to the vocabulary: share the world's, which lives as long.
    s->vocabulary_ = std::shared_ptr<const Vocabulary>(std::shared_ptr<const Vocabulary>(), &s->world_->vocabulary());
    s->state_ = s->world_->state();
    s->actions_ = s->world_->Actions();
    s->scene_ = s->world_->SceneNow();
  } else {
    for (const Experience& e : s->data_) {
      if (e.pre.objects().size() > env.limits.max_objects) {
        return Error::InvalidArgument("an experience has more than " + std::to_string(env.limits.max_objects) +
                                          " objects",
                                      "world.experiences");
      }
    }
    s->state_ = s->data_.front().pre;
  }
  s->learner_ = std::make_unique<learn::Learner>(*s->vocabulary_, request.learner);
  return s;
}

Result<GroundAtom> Session::ParseAction(const std::string& text) const {
  if (!world_) return Error::Semantic("a data session has no world to act in; step with a count", "action");
  auto a = prada::ParseAction(*vocabulary_, text, "action");
  if (!a.ok()) return Error::InvalidArgument(a.error().message(), "action");
  const GroundAtom& g = a.value();
  for (int i = 0; i < g.arity; ++i) {
    if (!world_->state().HasObject(g.args[static_cast<size_t>(i)])) {
      return Error::Semantic("action: object " + std::to_string(g.args[static_cast<size_t>(i)]) + " does not exist",
                             "action");
    }
  }
  return g;
}

std::optional<size_t> Session::StepsLeft() const {
  if (world_) return std::nullopt;
  return data_.size() - data_next_;
}

HistoryRecord Session::Learn(const Experience& e, const std::string& action_text, double world_seconds) {
  Result<learn::LearnReport> updated = learner_->Update(e);
  // The experience came from the world or was validated on upload, so the update does not
  // fail; were it to, the learner is as it was and the step changed no rule.
  learn::LearnReport report = updated.ok() ? std::move(updated).value() : learner_->report();
  if (!updated.ok()) report.changed_rules.clear();
  HistoryRecord r;
  r.step = static_cast<int64_t>(report.experiences_seen);
  r.action = action_text;
  r.learn_seconds = report.statistics.seconds;
  r.step_seconds = world_seconds + r.learn_seconds;
  r.score = report.score;
  r.experiences_seen = report.experiences_seen;
  r.experiences_stored = report.experiences_stored;
  r.rules = report.rules.rules.size();
  r.changed_rules = std::move(report.changed_rules);
  r.state_changed = e.changed();
  return r;
}

Status Session::Persist(const HistoryRecord& r, const std::string& record_json, const Experience& e) {
  StoredStep s;
  s.step = r.step;
  s.action = r.action;
  s.experience = api::ToJson(*vocabulary_, e).dump();
  s.record = record_json;
  s.agent_rng = RngJson(agent_rng_).dump();
  std::optional<std::string> snapshot;
  if (env_.limits.snapshot_interval > 0 && r.step % env_.limits.snapshot_interval == 0) {
    snapshot = api::SaveLearner(*vocabulary_, learner_->Save()).dump();
  }
  return env_.store->AppendStep(id_, s, snapshot);
}

void Session::AppendHistoryLocked(const HistoryRecord& r, const std::string& record_json) {
  history_.push_back(r);
  if (!history_json_.empty()) history_json_ += ',';
  history_json_starts_.push_back(history_json_.size());
  history_json_ += record_json;
}

void Session::Publish(const HistoryRecord& r, const std::string& record_json, Experience e) {
  RuleSet rules = learner_->rules();
  std::vector<GroundAtom> actions = world_ ? world_->Actions() : std::vector<GroundAtom>{};
  std::optional<Scene> scene = world_ ? world_->SceneNow() : std::nullopt;
  std::vector<Scene> frames = world_ ? world_->ReplayFrames() : std::vector<Scene>{};
  std::lock_guard<std::mutex> lock(mu_);
  AppendHistoryLocked(r, record_json);
  state_ = world_ ? world_->state() : e.post;
  experiences_.push_back(std::move(e));
  rules_ = std::move(rules);
  actions_ = std::move(actions);
  scene_ = std::move(scene);
  frames_ = std::move(frames);
}

Result<HistoryRecord> Session::Step(const std::optional<GroundAtom>& action) {
  if (failed_) return Error::Internal("the session could not be saved after an earlier step; it is read-only now");
  const auto t0 = std::chrono::steady_clock::now();
  Experience e;
  if (world_) {
    const GroundAtom a = action ? *action : world_->RandomAction(agent_rng_);
    RULELAB_ASSIGN_OR_RETURN(e, world_->Step(a, world_rng_));
  } else {
    if (action) return Error::Semantic("a data session has no world to act in; step with a count", "action");
    if (data_next_ >= data_.size()) return Error::Semantic("all uploaded experiences have been learned", "count");
    e = data_[data_next_++];
  }
  const double world_seconds = Seconds(t0);
  HistoryRecord r = Learn(e, ToString(*vocabulary_, e.action), world_seconds);
  const std::string record_json = ToJson(r).dump();
  if (Status s = Persist(r, record_json, e); !s.ok()) {
    failed_ = true;
    return s.error();
  }
  Publish(r, record_json, std::move(e));
  return r;
}

Status Session::Restore(const std::vector<StoredStep>& steps,
                        const std::optional<std::pair<int64_t, std::string>>& snapshot) {
  int64_t snapshot_step = 0;
  if (snapshot) {
    auto saved = api::LoadSavedLearner(api::Json::parse(snapshot->second, nullptr, false));
    if (!saved.ok()) return saved.error().WithContext("session " + id_ + ": learner snapshot");
    RULELAB_ASSIGN_OR_RETURN(learner_, learn::Learner::Restore(*vocabulary_, saved.value().state));
    snapshot_step = snapshot->first;
  }
  for (const StoredStep& s : steps) {
    const api::Json ej = api::Json::parse(s.experience, nullptr, false);
    auto stored = api::ExperienceFromJson(*vocabulary_, ej, "experience");
    if (!stored.ok()) return stored.error().WithContext("session " + id_ + ", step " + std::to_string(s.step));
    Experience e = std::move(stored).value();
    if (world_) {
      // The world replays the action; being deterministic, it must arrive where it did.
      auto replayed = world_->Step(e.action, world_rng_);
      if (!replayed.ok() || !(replayed.value().post == e.post)) {
        return Error::Internal("session " + id_ + ", step " + std::to_string(s.step) +
                               ": the world did not replay to the stored state");
      }
    } else {
      ++data_next_;
    }
    if (s.step > snapshot_step) (void)learner_->Update(e);
    RULELAB_ASSIGN_OR_RETURN(HistoryRecord r, HistoryRecordFromJson(api::Json::parse(s.record, nullptr, false)));
    RULELAB_ASSIGN_OR_RETURN(Rng::State rng, RngFromJson(api::Json::parse(s.agent_rng, nullptr, false)));
    agent_rng_.SetState(rng);
    std::lock_guard<std::mutex> lock(mu_);
    AppendHistoryLocked(r, ToJson(r).dump());
    experiences_.push_back(e);
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (world_) {
    state_ = world_->state();
    actions_ = world_->Actions();
    scene_ = world_->SceneNow();
    frames_ = world_->ReplayFrames();
  } else if (!experiences_.empty()) {
    state_ = experiences_.back().post;
  }
  rules_ = learner_->rules();
  return Status::Ok();
}

std::vector<HistoryRecord> Session::History(int64_t since) const {
  std::lock_guard<std::mutex> lock(mu_);
  const size_t from = static_cast<size_t>(std::clamp<int64_t>(since, 0, static_cast<int64_t>(history_.size())));
  return {history_.begin() + static_cast<std::ptrdiff_t>(from), history_.end()};
}

std::optional<HistoryRecord> Session::LastStep() const {
  std::lock_guard<std::mutex> lock(mu_);
  if (history_.empty()) return std::nullopt;
  return history_.back();
}

std::string Session::HistoryJson(int64_t since) const {
  std::lock_guard<std::mutex> lock(mu_);
  const size_t from = static_cast<size_t>(std::clamp<int64_t>(since, 0, static_cast<int64_t>(history_.size())));
  if (from == history_.size()) return "[]";
  std::string text;
  text.reserve(history_json_.size() - history_json_starts_[from] + 2);
  text += '[';
  text.append(history_json_, history_json_starts_[from]);
  text += ']';
  return text;
}

size_t Session::NumExperiences() const {
  std::lock_guard<std::mutex> lock(mu_);
  return experiences_.size();
}

std::vector<Experience> Session::Experiences(size_t offset, size_t limit) const {
  std::lock_guard<std::mutex> lock(mu_);
  if (offset >= experiences_.size()) return {};
  const size_t end = std::min(experiences_.size(), offset + limit);
  return {experiences_.begin() + static_cast<long>(offset), experiences_.begin() + static_cast<long>(end)};
}

State Session::CurrentState() const {
  std::lock_guard<std::mutex> lock(mu_);
  return state_;
}

RuleSet Session::Rules() const {
  std::lock_guard<std::mutex> lock(mu_);
  return rules_;
}

Session::PublishedRules Session::RulesWithStep() const {
  std::lock_guard<std::mutex> lock(mu_);
  PublishedRules p{rules_, static_cast<int64_t>(history_.size()), {}};
  if (!history_.empty()) p.changed = history_.back().changed_rules;
  return p;
}

std::vector<GroundAtom> Session::Actions() const {
  std::lock_guard<std::mutex> lock(mu_);
  return actions_;
}

std::optional<Scene> Session::CurrentScene() const {
  std::lock_guard<std::mutex> lock(mu_);
  return scene_;
}

std::vector<Scene> Session::LastActionFrames() const {
  std::lock_guard<std::mutex> lock(mu_);
  return frames_;
}

int64_t Session::steps() const {
  std::lock_guard<std::mutex> lock(mu_);
  return static_cast<int64_t>(history_.size());
}

}  // namespace rulelab::server
