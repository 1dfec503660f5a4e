// The QoS of each kind of deployment topic, shared by its writers and readers.
#pragma once

#include "transport/dds.h"

namespace rendezvous::dds {

// Sensor streams, poses and commands: only the newest matters.
inline constexpr QosSettings kStreamQos{true, false, 1};
// Scans: each one is mapped; a short queue absorbs a slow reader.
inline constexpr QosSettings kScanQos{true, false, 8};
// Election messages: none may be overwritten by the next heartbeat.
inline constexpr QosSettings kElectionQos{true, false, 32};
// State a late joiner needs at once: link state, run status, map snapshots.
inline constexpr QosSettings kLatchedQos{true, true, 1};

}  // namespace rendezvous::dds
