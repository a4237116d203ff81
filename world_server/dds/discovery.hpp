// What the world asks DDS discovery about the endpoints it has matched: who
// wrote a sample, in which partition, whether a participant still publishes,
// whether a frame writer reaches a robot's process. Reads only; no QoS is set here.
#pragma once

#include <dds/dds.h>

#include <string>

#include "world_server/core/stepper.hpp"

namespace swarm::world {

/// The participant of a writer matched by `reader` (all zero when it is not matched).
ParticipantId participant_of(dds_entity_t reader, dds_instance_handle_t publication);

/// The (first) partition of a writer matched by `reader`, or "" for the default one.
std::string partition_of(dds_entity_t reader, dds_instance_handle_t publication);

/// True when a writer of participant `pp` is matched by `reader` now.
bool still_publishes(dds_entity_t reader, const ParticipantId& pp);

/// True when `writer` has matched a reader of participant `pp`.
bool writer_reaches(dds_entity_t writer, const ParticipantId& pp);

}  // namespace swarm::world
