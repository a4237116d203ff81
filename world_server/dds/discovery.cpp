#include "world_server/dds/discovery.hpp"

#include <array>
#include <cstring>
#include <vector>

namespace swarm::world {

ParticipantId participant_of(dds_entity_t reader, dds_instance_handle_t publication) {
  ParticipantId g{};
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (!ep) return g;
  std::memcpy(g.data(), ep->participant_key.v, g.size());
  dds_builtintopic_free_endpoint(ep);
  return g;
}

std::string partition_of(dds_entity_t reader, dds_instance_handle_t publication) {
  std::string out;
  dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication);
  if (!ep) return out;
  uint32_t n = 0;
  char** ps = nullptr;
  if (ep->qos && dds_qget_partition(ep->qos, &n, &ps)) {
    if (n > 0 && ps[0]) out = ps[0];
    for (uint32_t i = 0; i < n; ++i) dds_free(ps[i]);
    dds_free(ps);
  }
  dds_builtintopic_free_endpoint(ep);
  return out;
}

bool still_publishes(dds_entity_t reader, const ParticipantId& pp) {
  std::vector<dds_instance_handle_t> hs(64);
  dds_return_t n = dds_get_matched_publications(reader, hs.data(), hs.size());
  if (n > static_cast<dds_return_t>(hs.size())) {
    hs.resize(static_cast<std::size_t>(n));
    n = dds_get_matched_publications(reader, hs.data(), hs.size());
  }
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(hs.size()); ++i) {
    if (participant_of(reader, hs[static_cast<std::size_t>(i)]) == pp) return true;
  }
  return false;
}

bool writer_reaches(dds_entity_t writer, const ParticipantId& pp) {
  std::array<dds_instance_handle_t, 16> hs{};
  const dds_return_t n = dds_get_matched_subscriptions(writer, hs.data(), hs.size());
  for (dds_return_t i = 0; i < n && i < static_cast<dds_return_t>(hs.size()); ++i) {
    dds_builtintopic_endpoint_t* ep = dds_get_matched_subscription_data(writer, hs[static_cast<std::size_t>(i)]);
    if (!ep) continue;
    const bool same = std::memcmp(ep->participant_key.v, pp.data(), pp.size()) == 0;
    dds_builtintopic_free_endpoint(ep);
    if (same) return true;
  }
  return false;
}

}  // namespace swarm::world
