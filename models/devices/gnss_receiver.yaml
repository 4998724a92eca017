# Emulated u-blox-class GNSS receiver (rig/devices/gnss_receiver_emulator.hpp) and its
# driver (autonomy/drivers/gnss_driver.hpp). Facts: shared/spec/devices.md.
rate_hz: {value: 5.0, unit: Hz, min: 0.1, max: 25.0, description: navigation epochs per second}
baud_rate: {value: 115200, unit: baud, min: 9600, max: 921600, description: serial line rate (an epoch of NMEA and NAV-PVT is about 700 bytes, so 5 Hz needs at least 38400)}
output_nmea: {value: true, unit: bool, description: send GGA RMC GSA VTG GSV every epoch}
output_ubx: {value: true, unit: bool, description: send UBX NAV-PVT every epoch}
talker: {value: GP, unit: text, description: NMEA talker id (GP for GPS only, GN for multi-constellation)}
leap_seconds: {value: 18, unit: s, min: 0, max: 60, description: GPS minus UTC (18 s since 2017-01-01)}
no_data_timeout_s: {value: 1.0, unit: s, min: 0.1, max: 60.0, description: the driver reports the receiver silent after this long without a fix}
utc_at_sim_start_s: {value: 1489838400, unit: s, min: 315964800, max: 4102444800, description: "UTC of the rig's simulated time 0 for the receivers it emulates, seconds since 1970 (2017-03-18 12:00:00, the MBZIRC 2017 Grand Challenge day; assumed)"}
