#include "capture_lasers.hpp"

#include <fmt/format.h>

#include "omniprof/io/atomic_file.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/laser/open_laser.hpp"

namespace omniprof::cli {

CaptureLasers::CaptureLasers(const std::vector<std::string>& uris, FrameSource* camera) : uris_(uris) {
  for (const std::string& uri : uris) {
    std::unique_ptr<LaserController> laser = open_laser(uri, LaserContext{camera});
    laser->set_emission(false);
    descriptions_.push_back(laser->describe());
    identities_.push_back(laser->identity());
    group_.add(std::move(laser));
  }
}

CaptureLasers::~CaptureLasers() {
  if (session_ && session_->active()) {
    session_.reset();  // its destructor switches off (best effort)
    log(false, group_.switch_off(), "exit");
  }
}

void CaptureLasers::log(bool on, bool confirmed, const std::string& why) {
  const std::lock_guard lock(mutex_);
  events_.push_back({monotonic_now_ns(), on, confirmed, why});
  if (!on) off_confirmed_ = confirmed;
}

void CaptureLasers::start() {
  if (group_.size() == 0) return;
  session_.emplace(group_);
  log(true, true, "acquisition start");
}

bool CaptureLasers::stop() noexcept {
  if (!session_) return true;
  try {
    session_->stop();
    log(false, true, "acquisition end");
    return true;
  } catch (const std::exception& e) {
    error_ = fmt::format("the lasers did not confirm off: {}", e.what());
    log(false, false, "acquisition end");
    return false;
  }
}

void CaptureLasers::emergency_off(const std::string& why) noexcept {
  if (group_.size() == 0) return;
  log(false, group_.switch_off(), why);
}

std::string CaptureLasers::progress_text() {
  if (group_.size() == 0) return {};
  try {
    const std::vector<LaserStatus> status = group_.member_status();
    std::size_t on = 0;
    std::size_t fault = 0;
    std::size_t interlock = 0;
    for (const LaserStatus& s : status) {
      on += s.emission;
      fault += s.fault;
      interlock += s.interlock_open;
    }
    std::string text = on == 0 ? "laser off" : fmt::format("laser ON {}/{}", on, status.size());
    if (fault > 0) text += fmt::format(" FAULT {}/{}", fault, status.size());
    if (interlock > 0) text += fmt::format(" INTERLOCK OPEN {}/{}", interlock, status.size());
    return text;
  } catch (const std::exception& e) {
    return fmt::format("laser ERROR ({})", e.what());
  }
}

nlohmann::json CaptureLasers::json() {
  nlohmann::json lasers = nlohmann::json::array();
  for (std::size_t i = 0; i < uris_.size(); ++i) {
    lasers.push_back({{"uri", uris_[i]},
                      {"device", descriptions_[i]},
                      {"model", identities_[i].model},
                      {"serial", identities_[i].serial},
                      {"firmware", identities_[i].firmware}});
  }
  const std::lock_guard lock(mutex_);
  nlohmann::json doc = {{"lasers", lasers},
                        {"on", session_ && session_->active()},
                        {"events", events_.size()},
                        {"off_confirmed", off_confirmed_}};
  if (!error_.empty()) doc["error"] = error_;
  return doc;
}

void CaptureLasers::write(const std::filesystem::path& dataset) {
  nlohmann::json doc = json();
  nlohmann::json events = nlohmann::json::array();
  {
    const std::lock_guard lock(mutex_);
    for (const Event& e : events_) {
      events.push_back({{"host_timestamp_ns", e.host_ns}, {"state", e.on ? "on" : "off"},
                        {"confirmed", e.confirmed}, {"cause", e.why}});
    }
  }
  doc["events"] = events;
  doc.erase("on");
  write_file_atomically(dataset / "lasers.json", doc.dump(2) + "\n");
}

}  // namespace omniprof::cli
