# Payload node on CAN (rod switch, electromagnet, LIDAR-Lite v3): docs/protocols/payload-node.md.
can_base_id: {value: 288, unit: id, min: 0, max: 2032, description: base 11-bit identifier of the node (288 = 0x120) (status base+0, heartbeat base+1, magnet command base+8)}
status_rate_hz: {value: 100.0, unit: Hz, min: 1.0, max: 1000.0, description: status frames per second from the node}
heartbeat_rate_hz: {value: 1.0, unit: Hz, min: 0.1, max: 100.0, description: heartbeat frames per second from the node}
command_rate_hz: {value: 10.0, unit: Hz, min: 1.0, max: 100.0, description: magnet commands per second from the autonomy}
command_timeout_s: {value: 0.5, unit: s, min: 0.05, max: 10.0, description: the node switches the magnet off after this long without a command (5 missed commands)}
no_data_timeout_s: {value: 0.1, unit: s, min: 0.01, max: 10.0, description: the driver reports the node silent after this long without a status frame (10 periods)}
