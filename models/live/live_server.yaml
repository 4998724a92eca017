# The live view of a run (rig/live, docs/live.md): `rig run --live`, `rig serve --live`.
# Each parameter: value, unit, min, max, description (linted by tests/params).
live_server:
  queue_messages: {value: 1000, unit: count, min: 1, max: 1000000, description: "messages waiting for one client at most; a message beyond is dropped and counted (the run never waits for a client): 1000 is about 2 s of every channel"}
  queue_bytes: {value: 16777216, unit: B, min: 1024, max: 4294967296, description: bytes waiting for one client at most (camera images are the large messages); beyond, messages are dropped and counted}
  socket_send_buffer_bytes: {value: 262144, unit: B, min: 4096, max: 67108864, description: "the kernel's send buffer of each client's socket (SO_SNDBUF; Linux doubles it): bounds how stale a slow client's data can get before the queue starts dropping; 256 kB is a few ms of the run on loopback or a LAN"}
  max_client_message_bytes: {value: 65536, unit: B, min: 256, max: 16777216, description: a longer message from a client closes its connection (a subscribe to every channel is a few kB)}
