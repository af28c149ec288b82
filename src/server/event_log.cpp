#include "sbcorla/server/event_log.hpp"

#include <algorithm>
#include <utility>

namespace sbcorla::server {

EventLog::EventLog(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

void EventLog::append(std::string name, std::string data) {
  {
    const std::lock_guard lock(mutex_);
    if (closed_) return;
    events_.push_back({std::move(name), std::move(data)});
    ++total_;
    if (events_.size() > capacity_) events_.pop_front();
  }
  changed_.notify_all();
}

void EventLog::close() {
  {
    const std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

void EventLog::wake() { changed_.notify_all(); }

EventLog::Slice EventLog::sliceLocked(std::size_t from) const {
  Slice s;
  const std::size_t first = total_ - events_.size();  // index of events_.front()
  std::size_t i = std::max(from, first);
  for (; i < total_; ++i) s.events.push_back(events_[i - first]);
  s.next = std::max(from, total_);
  s.ended = closed_;
  return s;
}

std::size_t EventLog::size() const {
  const std::lock_guard lock(mutex_);
  return total_;
}

bool EventLog::closed() const {
  const std::lock_guard lock(mutex_);
  return closed_;
}

std::vector<LoggedEvent> EventLog::kept() const {
  const std::lock_guard lock(mutex_);
  return {events_.begin(), events_.end()};
}

}  // namespace sbcorla::server
