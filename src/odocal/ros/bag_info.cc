// DescribeBag and the bag-info JSON: each topic's type, message count and
// log-time span (the recorder's clock), and, for messages with a
// std_msgs/Header, the span of their header stamps (the sender's clock), so
// that two recordings of one drive show that they overlap.
#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "nlohmann/json.hpp"
#include "odocal/bag/bag_reader.h"
#include "odocal/bag/message_decoder.h"
#include "odocal/ros/messages.h"
#include "odocal/ros_import.h"

namespace odocal {
namespace {

// One more header stamp of 'topic'.
void AddStamp(int64_t t_ns, BagTopic* topic) {
  topic->first_stamp_ns = topic->stamped_messages == 0
                              ? t_ns
                              : std::min(topic->first_stamp_ns, t_ns);
  topic->last_stamp_ns = topic->stamped_messages == 0
                             ? t_ns
                             : std::max(topic->last_stamp_ns, t_ns);
  ++topic->stamped_messages;
}

// Reads the header stamps of every message whose type has a header (only
// the header is decoded). A message whose header does not decode is counted
// in 'unstamped_messages' and otherwise skipped: bag-info describes, it does
// not judge.
bool ReadHeaderStamps(bag::BagReader* reader,
                      const std::map<std::string, size_t>& by_topic,
                      BagInfo* info,
                      std::string* error) {
  std::map<int, std::pair<BagTopic*, std::unique_ptr<bag::MessageDecoder>>>
      decoders;
  for (const bag::Connection& c : reader->connections()) {
    std::unique_ptr<bag::MessageDecoder> decoder;
    std::string ignored;
    if (!bag::MessageDecoder::Create(c, &decoder, &ignored) ||
        !decoder->has_header()) {
      continue;
    }
    BagTopic* topic = &info->topics[by_topic.at(c.topic)];
    topic->has_header = true;
    decoders[c.id] = {topic, std::move(decoder)};
  }
  if (decoders.empty()) return true;
  bag::Value value;
  return reader->ReadMessages(
      [&](const bag::Message& message) {
        const auto it = decoders.find(message.connection_id);
        if (it == decoders.end()) return true;
        std::string failure;
        int64_t t_ns = 0;
        if (it->second.second->DecodeHeader(
                message.data, message.size, &value, &failure) &&
            internal::HeaderStampNs(value, &t_ns, &failure)) {
          AddStamp(t_ns, it->second.first);
        } else {
          ++it->second.first->unstamped_messages;
        }
        return true;
      },
      error);
}

}  // namespace

bool DescribeBag(const std::string& path, BagInfo* info, std::string* error) {
  std::unique_ptr<bag::BagReader> reader = bag::OpenBag(path, error);
  if (reader == nullptr) return false;
  std::vector<bag::TopicSummary> summary;
  if (!bag::SummarizeBag(reader.get(), &summary, error)) return false;
  BagInfo out;
  out.path = path;
  out.format = bag::BagFormatName(reader->format());
  // Maps, not nested loops: a bag of T topics costs O(T log T).
  std::map<std::string, size_t> by_topic;
  std::multimap<int, size_t> topic_of_connection;
  for (const bag::Connection& c : reader->connections()) {
    const auto [known, added] = by_topic.emplace(c.topic, out.topics.size());
    if (added) {
      BagTopic topic;
      topic.topic = c.topic;
      topic.type = c.type;
      topic.roles = TopicRoles(c.type);
      out.topics.push_back(std::move(topic));
    }
    topic_of_connection.emplace(c.id, known->second);
  }
  for (const bag::TopicSummary& s : summary) {
    const auto range = topic_of_connection.equal_range(s.connection_id);
    for (auto it = range.first; it != range.second; ++it) {
      if (s.count == 0) continue;
      BagTopic& topic = out.topics[it->second];
      topic.first_ns = topic.messages == 0
                           ? s.first_ns
                           : std::min(topic.first_ns, s.first_ns);
      topic.last_ns =
          topic.messages == 0 ? s.last_ns : std::max(topic.last_ns, s.last_ns);
      topic.messages += s.count;
    }
  }
  if (!ReadHeaderStamps(reader.get(), by_topic, &out, error)) return false;
  *info = std::move(out);
  return true;
}

std::string BagInfoToJson(const BagInfo& info) {
  using Json = nlohmann::ordered_json;
  Json topics = Json::array();
  for (const BagTopic& topic : info.topics) {
    Json entry = {{"topic", topic.topic},
                  {"type", topic.type},
                  {"messages", topic.messages},
                  {"first_log_ns", topic.first_ns},
                  {"last_log_ns", topic.last_ns},
                  {"has_header", topic.has_header}};
    if (topic.has_header) {
      entry["stamped_messages"] = topic.stamped_messages;
      entry["unstamped_messages"] = topic.unstamped_messages;
      if (topic.stamped_messages > 0) {
        entry["first_stamp_ns"] = topic.first_stamp_ns;
        entry["last_stamp_ns"] = topic.last_stamp_ns;
      }
    }
    entry["roles"] = topic.roles;
    topics.push_back(std::move(entry));
  }
  const Json json = {{"format", "odocal-bag-info/1"},
                     {"path", info.path},
                     {"bag_format", info.format},
                     {"topics", std::move(topics)}};
  // Text from the file (topics, types) is escaped by the JSON writer;
  // invalid UTF-8 is replaced, never thrown on.
  return json.dump(2, ' ', false, Json::error_handler_t::replace);
}

}  // namespace odocal
