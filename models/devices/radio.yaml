# The team radio as the rig's relay (rig/devices/radio_relay.hpp) carries it:
# every UDP datagram between the base station, the MAVs and the rig's ground
# station. A scenario's `radio:` map overrides these. Delivery happens at the
# rig's period boundaries: the latency is rounded up to whole control periods,
# at least one.
latency_s: {value: 0.02, unit: s, min: 0.0, max: 10.0, description: one-way latency of every datagram (WiFi between MAVs and the ground; one 20 ms period)}
loss_probability: {value: 0.0, unit: '1', min: 0.0, max: 1.0, description: probability that a datagram is lost on a link (each receiver draws for itself; 0 by default so that the downlink events the rig scores arrive)}
queue_limit: {value: 4096, unit: count, min: 1, max: 1000000, description: datagrams in flight per link; more are dropped and counted (a node flooding the radio)}
