# Foot-switch bridge (Arduino Nano) protocol: docs/protocols/foot-switch-bridge.md.
baud_rate: {value: 115200, unit: baud, min: 9600, max: 1000000, description: USB serial line rate}
rate_hz: {value: 50.0, unit: Hz, min: 1.0, max: 500.0, description: periodic report rate (a report also goes out at once on every change)}
switch_count: {value: 8, unit: count, min: 1, max: 8, description: micro switches on the feet}
no_data_timeout_s: {value: 0.2, unit: s, min: 0.02, max: 10.0, description: the driver reports the bridge silent after this long without a frame (10 periods)}
