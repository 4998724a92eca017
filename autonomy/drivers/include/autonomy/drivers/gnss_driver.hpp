#pragma once
// The autonomy's GNSS receiver driver (optional on the MAV). The driver is
// shared with the base station and lives in firmware_bridge/gnss_driver; these
// names keep the autonomy's driver family in one place.

#include "firmware_bridge/gnss_driver/gnss_driver.hpp"

namespace autonomy::drivers {

using GnssDriver = firmware_bridge::gnss_driver::GnssDriver;
using GnssDriverConfig = firmware_bridge::gnss_driver::GnssDriverConfig;

}  // namespace autonomy::drivers
